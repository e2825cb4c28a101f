"""Commander: arming, modes, failsafes, battery, injected failures and the flight clock."""
