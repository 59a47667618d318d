# The simulator: a user of libdeckland exactly like the robot (Bullet, OSMesa, sea and sensors).
