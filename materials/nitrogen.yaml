# Nitrogen. Constants: the seed's table; the vapour diffusivity belongs to each pair.
name: nitrogen
aliases: [N2, Nitrogen]
state: gas
coolprop: Nitrogen
cantera: nitrogen
properties:
  rho0:  {value: 1.25,    unit: kg/m^3,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  mu:    {value: 3.0e-5,  unit: Pa s,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  kappa: {value: 0.026,   unit: W/(m K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  cp:    {value: 1040.0,  unit: J/(kg K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  M:     {value: 0.028,   unit: kg/mol,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
vapour_diffusivity:
  n-heptane: {value: 1.0e-5, unit: m^2/s, source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference) (n-heptane / nitrogen pair)"}
