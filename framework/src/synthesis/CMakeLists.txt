# Sylvester-equation designs (paper, Sections 3-4); see framework/include/pdeode/synthesis.
