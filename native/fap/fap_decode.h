// Decoder for ASCII MPEG-4 .fap streams as Xface, Greta and VREng write them.
//
// Format (see docs/formats.md): a header `VERSION NAME FPS NFRAMES` (NAME may hold spaces), then
// per frame a mask line of 68 or 69 0/1 tokens (token i is FAP i+1; a 69th is ignored) and a
// value line: the frame number, then one value per masked FAP in FAP order. FAP 1 (viseme) takes
// 4 tokens (Xface: select1 select2 blend def) or 1 (Greta: the viseme number); FAP 2 (expression)
// takes 6 tokens (select1 intensity1 select2 intensity2 init_face def) or 1. `#` starts a comment
// anywhere a token may start; blank lines, tabs, CRLF and a missing final newline are accepted.
#pragma once

#include <string>
#include <string_view>

#include "fap/fap_error.h"
#include "fap/fap_track.h"

namespace fapmuscle {

struct DecodeOptions {
  /// Copy an inner-lip FAP to its outer-lip counterpart (table field `counterpart`, 4..13 <->
  /// 51..60) in a frame that transmits only one of the two, as Xface does. Default on.
  bool fill_pairs = true;
  /// Copy a left/right FAP to its mirror (table field `mirror`) in a frame that transmits only
  /// one side. Xface and Greta do not do this, so it is off by default.
  bool fill_mirror = false;
  /// A header whose frame count differs from the frames in the file is an error (default);
  /// when false the frames actually present are kept.
  bool strict_frame_count = true;
  /// A value past this many times the far end of its FAP's range (the table's range, Greta's
  /// editor) is an error: no face moves that far, so the file is damaged or not in FAPU. The
  /// shared tracks reach 4.6 times at most. 0 takes every finite value (the parser's own tests).
  double value_limit = 100;
};

/// Decodes .fap text. `name` is the file name used in error messages.
/// Throws FapFormatError("name:line: reason") on any malformed input.
FapTrack decode_fap_text(std::string_view text, const std::string& name = "<text>",
                         const DecodeOptions& options = {});

/// Reads and decodes a .fap file. Throws FapIoError when it cannot be read, FapFormatError
/// (with `path` as the file name) when it is malformed.
FapTrack decode_fap_file(const std::string& path, const DecodeOptions& options = {});

/// Reads a whole file into a string (FapIoError when it cannot).
std::string read_text_file(const std::string& path);

}  // namespace fapmuscle
