# Liquid / gas pairs of the seed: shorthand `materials: {pair: water/air}` in a case.
water/air: {liquid: water, gas: air}
n-heptane/nitrogen: {liquid: n-heptane, gas: nitrogen}
iso-octane/air: {liquid: iso-octane, gas: air}
