# A valid species tape; the overrides (see the .expect file) name a species key, a legacy key
# and a section. A -c override never replaces a line inside a section.
nshell = 4
species convex {
    fraction = 0.1
    c0 = 1
    w = 1
    F = 1
}
