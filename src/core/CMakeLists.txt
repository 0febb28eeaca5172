target_sources(rtcal PRIVATE error.cc progress.cc units.cc version.cc)
