target_sources(rtcal PRIVATE atomic_file.cc error.cc geometry.cc progress.cc statistics.cc units.cc version.cc)
