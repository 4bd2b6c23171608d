"""Named tolerances of the kinematics, each with its reason. Lengths in mm, angles in rad."""

IK_VERIFY_MM = 1e-6
"""A candidate IK branch is kept when forward kinematics puts P5 within this distance of the target.
The closed forms lose about 1e-12 relative on a metre-sized robot, so 1e-6 mm is six orders above
rounding and far below any physical tolerance."""

ON_SURFACE_MM = 1e-6
"""A target whose equation residual exceeds this (mm) after the closed form is not on the
workspace; the acos of the branch equation is clamped only within this band."""

AXIS_PARALLEL_RAD = 1e-3
"""Two joint axes whose directions differ by less than this (0.057 deg) are parallel (SCARA).
A hand-shaped malleable link cannot be set more precisely than about a degree; 1e-3 rad keeps the
class-specific closed forms accurate to better than 1e-3 x the reach."""

AXES_MEET_MM = 1e-2
"""Two non-parallel axes whose common normal is shorter than this (mm) intersect (spherical when
they meet at the base point P1, PUMA-like elsewhere)."""

AT_BASE_MM = 1e-2
"""The intersection point of the axes is "at the base" (spherical class) within this distance of P1."""

DEGENERATE_AREA_MM2 = 1e-9
"""A reference triangle whose doubled area is below this times the robot's largest squared
distance (so about 1e-9 relative) is collinear: its dihedral angle is undefined and the robot is
refused."""

IK_POLISH_MM = 1e-2
"""An IK candidate that misses the target by less than this (but more than IK_VERIFY_MM) is
refined by Gauss-Newton steps on forward kinematics before it is verified. Near a fold of the branch
equation (the two elbow branches merge) the acos loses about the square root of machine precision,
about 1e-8 rad, i.e. 1e-5 mm on a metre-sized robot: two orders below this band, which is itself
far below any gap between distinct solutions."""
