# Liquid n-heptane. Constants: the seed's table; sigma at 20 C from the literature.
name: n-heptane
aliases: [heptane, nheptane, C7H16, n-Heptane]
state: liquid
coolprop: n-Heptane
cantera: heptane
properties:
  rho0:  {value: 684.0,   unit: kg/m^3,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  mu:    {value: 4.0e-4,  unit: Pa s,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  kappa: {value: 0.12,    unit: W/(m K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  cp:    {value: 2220.0,  unit: J/(kg K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  M:     {value: 0.1,     unit: kg/mol,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  h_v:   {value: 3.3e5,   unit: J/kg,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  T_B:   {value: 372.0,   unit: K,       source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  sigma: {value: 0.0202,  unit: N/m,     source: "Jasper, J. Phys. Chem. Ref. Data 1 (1972): 20.1-20.2 mN/m at 20 C"}
