"""Case-file expressions: arithmetic in x, y, z, the case parameters and named numpy
functions, evaluated by walking a whitelisted syntax tree (never Python's `eval`).

Allowed: numbers, the names given, + - * / // % **, unary + and -, comparisons, and calls of
the named functions with positional arguments. Anything else — attribute access
(`().__class__`), subscripts, lambdas, comprehensions, keyword arguments, strings — is rejected
with a message naming what was found, so a case file from someone else cannot run code.
"""
from __future__ import annotations

import ast
import operator
from typing import Any, Callable

import numpy as np

FUNCTIONS: dict[str, Callable] = {name: getattr(np, name) for name in (
    "sin", "cos", "tan", "exp", "log", "sqrt", "tanh", "abs", "where", "minimum", "maximum",
    "arctan2", "sinh", "cosh")}
CONSTANTS = {"pi": np.pi, "e": np.e}

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod,
           ast.Pow: operator.pow}
_UNARY = {ast.UAdd: operator.pos, ast.USub: operator.neg}
_COMPARE = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge,
            ast.Eq: operator.eq, ast.NotEq: operator.ne}


class ExpressionError(ValueError):
    """An expression uses something outside the whitelist, or names an unknown value."""


def evaluate_expression(text: str, names: dict[str, Any]) -> Any:
    """Value of `text` with the given names (plus the functions and constants above)."""
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"not an expression: {exc.msg}") from None
    scope = {**CONSTANTS, **names}
    return _eval(tree.body, scope)


def _eval(node: ast.AST, scope: dict[str, Any]) -> Any:
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise ExpressionError(f"only numbers are allowed, not {node.value!r}")
        return node.value
    if isinstance(node, ast.Name):
        if node.id in scope:
            return scope[node.id]
        known = sorted(set(scope) | set(FUNCTIONS))
        raise ExpressionError(f"unknown name {node.id!r}; known: {', '.join(known)}")
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        return _BINARY[type(node.op)](_eval(node.left, scope), _eval(node.right, scope))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_eval(node.operand, scope))
    if isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in _COMPARE:
        return _COMPARE[type(node.ops[0])](_eval(node.left, scope), _eval(node.comparators[0], scope))
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            raise ExpressionError(f"only calls of {', '.join(sorted(FUNCTIONS))} are allowed")
        if node.keywords:
            raise ExpressionError("keyword arguments are not allowed")
        return FUNCTIONS[node.func.id](*[_eval(a, scope) for a in node.args])
    raise ExpressionError(f"{type(node).__name__} is not allowed in a case expression "
                          "(arithmetic, comparisons, parameters, x/y/z and the named functions only)")
