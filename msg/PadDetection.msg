# What pad_detector made of one image, published for every image it processed (pad_pose only
# carries reliable estimates). header.stamp is the image's capture time.
Header header
bool found                       # tags of the layout were seen
bool reliable                    # the pose is trusted (published on pad_pose)
int32[] tags                     # ids used, ascending
float64 reprojection_error_px    # RMS over the corners used
