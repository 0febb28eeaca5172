target_sources(rtcal PRIVATE paper_quadric.cc quadric.cc)
