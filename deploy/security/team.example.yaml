# Members of one team's DDS-Security set, read by make-certs.sh (deploy/security/make-certs.sh).
# Every key is required.
team: bitbots            # team name ([A-Za-z0-9_-]); certificates carry O=<team>, the DDS partition is "team_<team>"
domain_ids: [0, 232]     # DDS domain id range (min, max) of the governance and permissions rules; 0..232
validity_days: 365       # member certificates and permissions are valid from now for this many days
members:                 # one entry per participant identity; names are unique, [A-Za-z0-9_-], not "ca"
  - {name: robot1, kind: robot}    # kind robot: publishes and subscribes team/pose (and robot-local topics)
  - {name: robot2, kind: robot}
  - {name: robot3, kind: robot}
  - {name: bench, kind: laptop}    # kind laptop: reads team/pose (and robot-local topics), writes only control
