# Intel RealSense D435 colour stream at 1280x720, in ROS sensor_msgs/CameraInfo fields (as
# `ros2 topic echo /camera/color/camera_info` prints them; `K`/`D` and the
# camera_calibration_parsers names image_width/camera_matrix also load). Nominal values.
width: 1280
height: 720
distortion_model: plumb_bob   # plumb_bob | equidistant | none
d: [0.0, 0.0, 0.0, 0.0, 0.0]  # plumb_bob: [k1, k2, p1, p2, k3]; equidistant: [k1, k2, k3, k4]
k: [906.0, 0.0, 640.0,
    0.0, 906.0, 360.0,
    0.0, 0.0, 1.0]
