# The drive log's imu_1934.csv (rtklibexplorer/GNSS_IMU; its README): no header, 100 Hz,
# accel x, y, z in g, gyro x, y, z in deg/s, then the IMU's ms since power-up. Sensor axes as
# the chip's; sensor_to_body_deg in import.yaml turns them into the car's FRD.
description: rtklibexplorer drive log, consumer MEMS IMU CSV
delimiter: ","
header_lines: 0
fields: 7
time: {column: 7, unit: ms, base: tick}   # put on GPST by imu_1934.csv.tag
accel: {columns: [1, 2, 3], unit: g}
gyro: {columns: [4, 5, 6], unit: deg/s}
increments: false
repeated_rows: drop           # ~1100 rows repeat the previous sample 8-9 ms later
incomplete_last_line: drop    # the log may be cut mid-line
