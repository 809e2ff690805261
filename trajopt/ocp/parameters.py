"""The problem parameters: values a solve sets without rebuilding the NLP."""

#: Names of the problem parameters, in the order of the parameter vector.
PARAMETER_NAMES = (
    "dt",  # knot interval [s]
    "vx", "vy", "yaw_rate",  # commanded velocity in the heading frame
    "dx", "dy", "dyaw",  # stride over the horizon, world frame
    "clearance",  # swing-foot apex above the terrain [m]
    "mu",  # friction-pyramid coefficient (inner pyramid of the cone)
    "height",  # nominal base height [m]
)
