# One box from the detector, exactly as it reported it.
string label
# Confidence, 0..1.
float64 confidence
# Corners on the scene image, pixels from the top-left corner.
float64 x_min_px
float64 y_min_px
float64 x_max_px
float64 y_max_px
