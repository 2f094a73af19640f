# The gestures a competition-layout arena knows (its Markdown files list none); an XML arena
# reads Gestures.xml instead.
gestures: [waving, raising their left arm, raising their right arm, pointing to the left,
           pointing to the right]
