# Example venue file: a real AdultSize field that was measured slightly smaller than the rules.
#
# A venue file names a base file and sets only the keys whose measured value differs from it;
# every other key is inherited. Copy this file per venue (for example config/field/venue_<city>.yaml),
# measure between line centres as described in adult_size.yaml, and pass it to the localizer instead
# of the base file. Keys and units are exactly those of the base file; unknown keys are errors.

# The file this one starts from, relative to this file's directory. A base may itself have a base
# (cycles are errors); the file at the end of the chain must set every dimension.
base: adult_size.yaml

# Name used in logs. Not inherited from the base: without it the name is "venue_example".
name: venue_example

# Measured touch line length [m], goal line centre to goal line centre (rules: 14.0).
field_length: 13.9

# Measured goal line length [m], touch line centre to touch line centre (rules: 9.0).
field_width: 8.9

# Venue-specific landmarks (format in adult_size.yaml). When given here, this list replaces the
# base file's list instead of extending it. Uncomment to add, for example, a pole beside the field:
# extra_landmarks:
#   - {name: venue_pole_left, type: goalpost, x: 0.0, y: 5.2}
