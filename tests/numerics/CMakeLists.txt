# Unit tests of framework/include/pdeode/numerics (owned with that folder).
