# The oba executable (added once its commands land).
