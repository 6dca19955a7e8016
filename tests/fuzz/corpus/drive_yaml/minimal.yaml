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
cameras: []
frames: frames.csv
poses: poses.csv
