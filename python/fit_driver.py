"""What `jamlab fit` runs (src/app/fit_command.cpp execs it with Debian's Python): the fitting loop
of python/jamlab_fit, which the directory of this file puts on the import path."""

import sys

from jamlab_fit.driver import main

sys.exit(main(sys.argv[1:]))
