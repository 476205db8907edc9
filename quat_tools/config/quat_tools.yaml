# Default parameters of the quat_tools node (installed to share/quat_tools/config).
# Start with: ros2 run quat_tools quat_tools_node --ros-args --params-file <this file>
/**:
  ros__parameters:
    # Frame of the published and returned PoseArray and QuaternionArray.
    frame_id: "map"
    # Orientations in the start-up and periodic PoseArray (1 .. max_sample_count).
    sample_count: 1000
    # "random" (uniform, Haar) or "super_fibonacci" (deterministic, even coverage).
    sampling_method: "random"
    # >= 0 seeds the node's random stream (reproducible topic); < 0 uses fresh entropy.
    seed: -1
    # Seconds between fresh PoseArray publications; 0 publishes only at start-up and on request.
    publish_period: 0.0
    # Largest count a SampleOrientations request or sample_count may ask for (hard cap 1000000).
    max_sample_count: 100000
    # Largest number of orientations in a compact (QuaternionArray) request or response
    # (hard cap 10000000).
    max_compact_count: 1000000
    # Largest |R^T R - I| entry accepted from an input matrix unless project_to_nearest is set.
    matrix_tolerance: 1.0e-3
    # An input quaternion whose norm is off 1 by more than this is normalized with a note.
    quaternion_norm_tolerance: 1.0e-6
