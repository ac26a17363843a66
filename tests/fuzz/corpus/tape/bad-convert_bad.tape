# Bad convert sections.
nshell = 10
iterations = 10
species normal { fraction = 0.2 c0 = 0.8 w = 2 F = 0.5 }
species aligned { count = 0 c0 = 0.8 w = 2 F = 0.5 force_model = 16 }
convert {
    from = normall
    to = aligned
    fraction = 0.5
    at_iteration = 2
}
convert {
    from = normal
    to = normal
    fraction = 1.5
    at_iteration = -1
}
convert {
    from = normal
}
convert {
    from = normal
    to = aligned
    fraction = 0.1
    at_iteration = 20
}
convert aligned {
    from = normal
    to = aligned
    fraction = 0.1
    at_iteration = 1
}
