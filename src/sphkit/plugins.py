"""Plugin discovery: the entry-point group ``sphkit`` plus modules a case names."""
from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from dataclasses import dataclass
from pathlib import Path

import pluggy

from . import hookspecs
from .api import STAGES, Physics

ENTRY_POINT_GROUP = "sphkit"


@dataclass(frozen=True)
class Offer:
    """One physics class found by discovery, and where it came from."""

    cls: type[Physics]
    source: str


def _load_module(spec: str, base_dir: Path | None):
    """Import a user plugin given as a dotted module name or a path to a .py file."""
    path = Path(spec)
    if spec.endswith(".py"):
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        if not path.exists():
            raise FileNotFoundError(f"plugins: file {str(path)!r} does not exist")
        # a name stable across processes: generated loops import the plugin's terms by it
        digest = hashlib.sha256(str(path.resolve()).encode()).hexdigest()[:10]
        name = f"sphkit_user_{path.stem}_{digest}"
        if name in sys.modules:
            return sys.modules[name], str(path)
        mod_spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(mod_spec)
        sys.modules[name] = module
        mod_spec.loader.exec_module(module)
        return module, str(path)
    try:
        return importlib.import_module(spec), f"module {spec}"
    except ImportError as exc:
        raise ImportError(f"plugins: cannot import {spec!r}: {exc}") from exc


def material_backends(pm: pluggy.PluginManager) -> dict[str, tuple[object, str]]:
    """Material backends offered through `sphkit_material_backends`, with where they came from."""
    sources = {id(p): f"entry point of {d.project_name} ({p.__name__})" for p, d in pm.list_plugin_distinfo()}
    out: dict[str, tuple[object, str]] = {}
    for impl in pm.hook.sphkit_material_backends.get_hookimpls():
        for backend in impl.function() or []:
            if not getattr(backend, "name", ""):
                raise TypeError(f"{impl.plugin_name}: a material backend needs a name")
            out[backend.name] = (backend, sources.get(id(impl.plugin), f"case plugin {impl.plugin_name}"))
    return out


def discover(extra: list[str] | tuple[str, ...] = (), base_dir: Path | None = None
             ) -> tuple[pluggy.PluginManager, dict[str, Offer]]:
    """Global plugin manager with installed and case-named modules, and the physics offered."""
    pm = pluggy.PluginManager("sphkit")
    pm.add_hookspecs(hookspecs)
    pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP)
    sources = {}
    for plugin, dist in pm.list_plugin_distinfo():
        sources[id(plugin)] = f"entry point of {dist.project_name} {dist.version} ({plugin.__name__})"
    for spec in extra:
        module, where = _load_module(spec, base_dir)
        if pm.is_registered(module):
            continue
        pm.register(module)
        sources[id(module)] = f"case plugin {where}"
    offers: dict[str, Offer] = {}
    for impl in pm.hook.sphkit_physics.get_hookimpls():
        for cls in impl.function() or []:
            _check_physics_class(cls, impl.plugin_name)
            if cls.name in offers and offers[cls.name].cls is not cls:
                raise ValueError(f"two plugins offer physics {cls.name!r}: "
                                 f"{offers[cls.name].source} and {impl.plugin_name}")
            offers[cls.name] = Offer(cls, sources.get(id(impl.plugin), impl.plugin_name))
    return pm, offers


def _check_physics_class(cls, where: str) -> None:
    if not (isinstance(cls, type) and issubclass(cls, Physics)) or not cls.name:
        raise TypeError(f"{where}: sphkit_physics must return Physics subclasses with a name")
    if cls.stage not in STAGES:
        raise ValueError(f"{where}: physics {cls.name!r} has stage {cls.stage!r}; "
                         f"choose one of {STAGES}")
    if cls.section not in ("physics", "analysis"):
        raise ValueError(f"{where}: physics {cls.name!r} has section {cls.section!r}")
