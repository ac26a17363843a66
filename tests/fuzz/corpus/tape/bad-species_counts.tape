# count and fraction: both, neither, out of range; and counts that add up to more than N.
nshell = 4
species both {
    count = 10
    fraction = 0.1
    c0 = 1
    w = 1
    F = 1
}
species neither {
    c0 = 1
    w = 1
    F = 1
}
species too_much {
    fraction = 1.5
    c0 = 1
    w = 1
    F = 1
}
species negative {
    count = -1
    c0 = 1
    w = 1
    F = 1
}
