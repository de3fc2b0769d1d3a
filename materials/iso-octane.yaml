# Liquid iso-octane (2,2,4-trimethylpentane). Constants: the seed's table; sigma from the literature.
name: iso-octane
aliases: [isooctane, IC8H18, i-octane, "2,2,4-trimethylpentane"]
state: liquid
properties:
  rho0:  {value: 692.0,   unit: kg/m^3,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  mu:    {value: 4.0e-4,  unit: Pa s,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  kappa: {value: 0.1,     unit: W/(m K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  cp:    {value: 2100.0,  unit: J/(kg K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  M:     {value: 0.114,   unit: kg/mol,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  h_v:   {value: 3.1e5,   unit: J/kg,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  T_B:   {value: 372.0,   unit: K,       source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  sigma: {value: 0.0188,  unit: N/m,     source: "Jasper, J. Phys. Chem. Ref. Data 1 (1972): 18.8 mN/m at 20 C"}
