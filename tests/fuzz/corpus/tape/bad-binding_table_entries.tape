# Bad binding_table entries: unknown species, not of the form a:b=w, a bad number, a pair twice,
# and an unquoted entry.
nshell = 10
binding = table
species convex { count = 10 c0 = 1 w = 1 F = 1 }
species concave { count = 10 c0 = -1 w = 1 F = 0 }
binding_table = {
    "convex:concave=0.5",
    "convx:concave=1",
    "convex-concave=1",
    "convex:convex=strong",
    "concave:convex=0.7",
    "membrane:nobody=1"
}
binding_table_entries_ok = 1
