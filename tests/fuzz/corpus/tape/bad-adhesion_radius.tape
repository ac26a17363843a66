# a cylindrical substrate needs a radius
type_of_adhesion_model=4
adhesion_switch=1
adhesion_radius=0
