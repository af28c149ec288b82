# Every robot must obtain its own global position f1 (for its motor schema ms).
name: navigate
requires: [f1]
