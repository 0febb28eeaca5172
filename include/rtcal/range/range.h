#pragma once

/// \file
/// The range-triangulation API in one include: stations (station.h), tracks and smoothing
/// (track.h), evaluation of other instruments (evaluation.h) and the session that ties them
/// together (range_session.h). See docs/range.md for the model and the file formats.

#include "rtcal/range/evaluation.h"
#include "rtcal/range/range_session.h"
#include "rtcal/range/station.h"
#include "rtcal/range/track.h"
