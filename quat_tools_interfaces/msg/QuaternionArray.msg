# A set of orientations in compact form: n unit quaternions in one flat float64 array.
#
# Layout: n x 4, row-major, [x0, y0, z0, w0, x1, y1, z1, w1, ...]; len(xyzw) = 4 n.
# Each quaternion is (x, y, z, w) like geometry_msgs/Quaternion. Outputs of quat_tools are unit
# and canonical (w >= 0; if w == 0, the first non-zero of x, y, z is positive).
# In Python, numpy.asarray(msg.xyzw).reshape(-1, 4) views the set as an (n, 4) array without a
# copy (quat_tools.messages.quats_from_array_msg).
# Compared with geometry_msgs/PoseArray it carries 4 instead of 7 numbers per orientation and
# no per-element message objects, so 10^6 orientations (32 MB) travel and deserialize fast.

# stamp: when the set was made; frame_id: the frame the orientations are expressed in.
std_msgs/Header header
# n x 4 quaternion components, row-major [x0, y0, z0, w0, x1, ...].
float64[] xyzw
