#pragma once
// The received bytes of a session file, framed as the live link framed them when it recorded
// them: the same counters (docs/session-format.md, "Counters"), so that `imuwb record`, the
// workstation's live panel and `imuwb info` give one number for the same bytes.
#include <filesystem>

#include "imuwb/common/progress.hpp"
#include "imuwb/protocol/capture_summary.hpp"

namespace imuwb::session {

// Every Line and Bytes record's received bytes, in file order, through one CaptureSummarizer;
// the stream breaks (end_segment) where a recording resumed after a lost port (#RESUME), as
// the live framer restarted there. Markers and the header carry no received bytes. A file that
// cannot be read gives status Error naming it; malformed records are skipped (the session
// loader reports them). `summary.source` is the path.
protocol::CaptureSummary summarize_session_stream(const std::filesystem::path& path,
                                                  const ProgressFn& progress = {});

}  // namespace imuwb::session
