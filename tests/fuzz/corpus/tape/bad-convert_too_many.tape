# Five conversions: at most TS_MAX_CONVERSIONS = 4.
nshell = 10
species a { fraction = 0.2 c0 = 1 w = 1 F = 0 }
species b { count = 0 c0 = 1 w = 1 F = 0 }
convert { from = a to = b fraction = 0.1 at_iteration = 1 }
convert { from = a to = b fraction = 0.1 at_iteration = 2 }
convert { from = a to = b fraction = 0.1 at_iteration = 3 }
convert { from = b to = a fraction = 0.1 at_iteration = 4 }
convert { from = b to = a fraction = 0.1 at_iteration = 5 }
