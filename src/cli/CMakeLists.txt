# command line
