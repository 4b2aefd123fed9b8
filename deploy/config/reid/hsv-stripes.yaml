# yaml-language-server: $schema=../cort-reid.schema.json
# cort-reid's embedded default: per-stripe HSV histograms, no weights.
backend: hsv-stripes
hsv:
  stripes: 6
  hue_bins: 8
  value_bins: 4
