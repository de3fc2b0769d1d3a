# Air. Constants: the seed's table; the vapour diffusivity belongs to each pair.
name: air
aliases: [Air]
state: gas
coolprop: Air
properties:
  rho0:  {value: 1.2,     unit: kg/m^3,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  mu:    {value: 2.0e-5,  unit: Pa s,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  kappa: {value: 0.046,   unit: W/(m K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  cp:    {value: 1000.0,  unit: J/(kg K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  M:     {value: 0.029,   unit: kg/mol,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
vapour_diffusivity:
  water:      {value: 2.0e-5, unit: m^2/s, source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference) (water / air pair)"}
  iso-octane: {value: 9.0e-6, unit: m^2/s, source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference) (iso-octane / air pair)"}
