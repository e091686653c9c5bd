#pragma once
/// Where the tool controller sends pen samples: the seam between input and the paint engine.
#include "capriccio/paint/stroke.h"

namespace capriccio::app {

/// Receives one stroke at a time: begin, samples, then end (commit) or cancel (take it back).
/// Samples are in image pixel coordinates (pixel (i, j) has its centre at (i + 0.5, j + 0.5)),
/// time in seconds since the stroke began.
class StrokeSink {
public:
    virtual ~StrokeSink() = default;
    virtual void begin_stroke(const paint::StrokeSample& first) = 0;
    virtual void add_sample(const paint::StrokeSample& sample) = 0;
    virtual void end_stroke() = 0;
    virtual void cancel_stroke() = 0;
};

} // namespace capriccio::app
