# Each gender and the words that name it (boys, men, man, male -> male).
genders:
  male: [male, males, man, men, boy, boys, gentleman, gentlemen]
  female: [female, females, woman, women, girl, girls, lady, ladies]
