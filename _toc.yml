# Table of contents: one executable chapter per figure group.
format: jb-book
root: book/intro
parts:
  - caption: Chapters
    chapters:
      - file: notebooks/00_morphology
  - caption: Back matter
    chapters:
      - file: book/references
      - file: book/appendix
