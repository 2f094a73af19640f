# Extreme-attribute words of the findobjcatextreme and findthreecatextreme commands,
# reported as written.
obj_properties: [biggest, largest, smallest, heaviest, lightest, thinnest, thickest, tallest, shortest]
