format: trav-drive/1
name: fuzz
vehicle:
  wheelbase: 2.8
  track_width: 1.6
  wheel_width: 0.3
  length: 4.5
  width: 2
  base_to_ground: 0
  min_turning_radius: 5
lidar:
  folder: lidar
  T_vehicle_lidar: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1.8, 0, 0, 0, 1]
cameras:
  - name: "front"
    folder: "camera_front"
    width: 640
    height: 400
    K: [400, 0, 319.5, 0, 400, 199.5, 0, 0, 1]
    distortion_model: plumb_bob
    distortion: [0.01, -0.002, 0, 0, 0]
    T_camera_lidar: [0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1]
frames: frames.csv
poses: poses.csv
pose_max_gap: 0.5
