# Unknown keys inside a species section: a typo (with a suggestion), a global key and a key of
# convert sections; an unknown key at the top level that belongs to species sections.
nshell = 10
species convex {
    cout = 450
    c0 = 1.0
    w = 1.0
    F = 1.0
    nshell = 12
    from = "membrane"
}
inhibitor = yes
