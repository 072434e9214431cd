target_sources(eom_objects PRIVATE la.c sparse.c pick.c qrp.c)
