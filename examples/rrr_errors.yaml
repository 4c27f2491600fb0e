# Errors of the R-R-R's geometry and joints, for `chainacc errors --params` (see the guide's
# chapter on geometric errors). A bare number is SI; a unit converts.
joint2.origin.z: 0.05 mm          # a signed value: the linear, second-order and exact models use it
joint3.axis.kz: 0.1 mrad          # as given, the worst case as the bound |e_j|
tool.z: { value: -0.1 mm, sigma: 0.05 mm }
joint1.q: { sigma: 0.005 deg }    # a standard deviation
