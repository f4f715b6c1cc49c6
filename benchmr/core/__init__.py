"""The planning core: the problem, the one counted motion check, path kinds and their evaluation."""
