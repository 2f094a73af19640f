"""The Pepper-like robot: its body (:mod:`.model`) and its profile (:mod:`.profile`)."""
