# The binding's version: that of the libeom it was written for.  A CMake
# test checks it against project(VERSION) and include/eom/eom.h.
# SPDX-License-Identifier: GPL-2.0-or-later
VERSION_MAJOR = 0
VERSION_MINOR = 1
VERSION_PATCH = 0
__version__ = "%d.%d.%d" % (VERSION_MAJOR, VERSION_MINOR, VERSION_PATCH)
