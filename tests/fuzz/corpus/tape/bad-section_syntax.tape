# Section syntax: a section used as a key, ';' as a separator, a nested section, a missing '{',
# and a section that is never closed (libconfuse 3.3 accepts that silently).
nshell = 10
species = 3
species a { count = 3; c0 = 1 w = 1 F = 1 }
species b {
    count = 3
    c0 = 1
    w = 1
    F = 1
    convert { from = a }
}
species c count = 3
species d {
    count = 3
    c0 = 1
    w = 1
    F = 1
