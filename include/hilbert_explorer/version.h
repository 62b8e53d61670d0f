#pragma once
/// \file version.h
/// Library version, for apps' --version and saved-file headers.
namespace hilbert_explorer {
/// "MAJOR.MINOR.PATCH" of the library that was linked.
const char* versionString();
}  // namespace hilbert_explorer
