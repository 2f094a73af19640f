# Words of the yesno frameset (keys quoted: YAML would read bare yes/no as booleans).
"yes": ["yes", "yeah", "yep", "yup", "sure", "of course", "okay", "ok", "alright", "affirmative", "certainly", "i will", "i can", "why not"]
"no": ["no", "nope", "nah", "no way", "i won't", "i will not", "i can't", "i cannot", "negative", "not now"]
