####### Polymer (brush) definitions ###########
# npoly is a number of polymers attached to npoly distinct vertices on vesicle
npoly=3
# nmono is a number of monomers in each polymer: accepted and ignored
nmono=20
k_spring=800
