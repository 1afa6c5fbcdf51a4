#pragma once
/// \file
/// scan_grid's command line, parsed and validated apart from its run, for the app and its fuzzer.
#include "scan_campaign.hpp"

namespace slipwalk {

/// What scan_grid is asked to do: the campaign, validated but for its paths (which the
/// campaign's rank 0 checks).
using ScanGridCommand = ScanCampaign;

/// Parses and validates scan_grid's arguments into `command`: -1 when the scan should go on,
/// else the exit code, with the help or a one-line error printed. Reads the experiment file if
/// one is named, and nothing else.
int parse_scan_grid_command(int argc, const char* const* argv, ScanGridCommand& command);

} // namespace slipwalk
