# Eight CMC species: at most TS_MAX_SPECIES - 1 = 7 (species 0 is the membrane).
nshell = 10
species s1 { count = 1 c0 = 1 w = 1 F = 0 }
species s2 { count = 1 c0 = 1 w = 1 F = 0 }
species s3 { count = 1 c0 = 1 w = 1 F = 0 }
species s4 { count = 1 c0 = 1 w = 1 F = 0 }
species s5 { count = 1 c0 = 1 w = 1 F = 0 }
species s6 { count = 1 c0 = 1 w = 1 F = 0 }
species s7 { count = 1 c0 = 1 w = 1 F = 0 }
species s8 { count = 1 c0 = 1 w = 1 F = 0 }
