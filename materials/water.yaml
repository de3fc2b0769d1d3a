# Liquid water. Constants: the seed's table; sigma at 20 C from the literature.
name: water
aliases: [H2O, Water]
state: liquid
coolprop: Water
cantera: water
properties:
  rho0:  {value: 1000.0,  unit: kg/m^3,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  mu:    {value: 1.0e-3,  unit: Pa s,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  kappa: {value: 0.6,     unit: W/(m K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  cp:    {value: 4180.0,  unit: J/(kg K), source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  M:     {value: 0.018,   unit: kg/mol,  source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  h_v:   {value: 2.3e6,   unit: J/kg,    source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  T_B:   {value: 373.0,   unit: K,       source: "seed table: Yang, Kong & Liu, SPHERIC 2017 (shared/reference)"}
  sigma: {value: 0.0728,  unit: N/m,     source: "Vargaftik, Volkov & Voljak, J. Phys. Chem. Ref. Data 12 (1983): 72.8 mN/m at 20 C"}
