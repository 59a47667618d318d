# Perception settings (deckland::PerceptionConfig): AprilTag detection and the pad-centre estimate.
# Every key is optional; the values below are the defaults. Unknown keys are refused.
detector:
  decimation: 2.0            # AprilTag quad_decimate, [1, 8]: finds the 0.20 m tags from 4 m at 640x480
  threads: 1                 # AprilTag worker threads, [1, 64]
  quad_sigma: 0.0            # Gaussian blur before quad detection, px, >= 0
  refine_edges: true         # AprilTag refine_edges
  decode_sharpening: 0.25    # AprilTag decode_sharpening, >= 0
  min_decision_margin: 12.0  # detections below this decision margin are dropped, grey levels (see tag_detector.h)
  ambiguity_ratio: 2.0       # a tag's flipped pose is a rival unless its error is this many times worse, >= 1
  ambiguity_margin_px: 0.3   # ... and this many pixels worse, px
estimator:
  method: joint              # joint (one pose from all corners) or area_weighted (the paper's eq. (1) average)
  max_reprojection_error_px: 2.0  # a reliable estimate's RMS reprojection error is below this, px
  ambiguity_ratio: 2.0       # joint: the rival solution's error ratio that settles the ambiguity, >= 1
  ambiguity_margin_px: 0.3   # joint: ... and its margin, px
  max_disagreement_rad: 0.1745    # area_weighted: a tag further than this from the mean is dropped, rad
  prior_max_age_s: 0.5       # the previous estimate resolves the ambiguity when at most this old, s
  prior_max_angle_rad: 0.1745     # ... and a solution agrees with it within this angle, rad
tracking:                    # where each frame is searched (deckland::TrackingConfig, pad_tracker.h)
  enabled: true              # search the region where the pad is predicted, not every frame whole
  full_search_every: 15      # the whole frame is searched at least every this many frames, [1, 1000]
  max_prediction_age_s: 0.2  # a last estimate older than this predicts nothing (whole frame), s, (0, 10]
  roi_margin_px: 16.0        # the region: the predicted tags' box widened by this on each side, px, [0, 10000]
  roi_margin_fraction: 0.15  # ... plus this fraction of the box's larger side, [0, 10]
  min_decimated_tag_px: 16.0 # a search's decimation keeps its smallest found tag at least this wide, px, [4, 1000]
  max_decimation: 8.0        # largest decimation of a region, [1, 8]
  untracked_search_every: 3  # without the pad for a while, only every this many frames are searched (whole), [1, 30]
  untracked_after_frames: 30 # ... once this many frames in a row since the pad was lost (before it is first found: at once), each searched whole, found no pad, [1, 1000]
