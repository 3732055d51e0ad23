// Checks on what a command is about to write, made before any work starts: an output must
// not be one of the command's inputs (the same file by inode, also through symlinks), and a
// file's extension must agree with the format written into it. Every command that writes
// files calls these; failures throw std::invalid_argument (exit 2) and nothing is touched.
#pragma once

#include <string>
#include <vector>

namespace kine::cli {

// The format to write `path` in, one of `formats` (each also its file extension: "bvh"
// means .bvh, compared without regard to case). `format` is --format as given, empty when
// not given: then the extension names it. Given, it must be one of `formats` and agree with
// the extension (`--format bvh -o x.glb` is an error). A device or FIFO (`-o /dev/null`) has
// no extension: it needs --format and is written through, except for formats that write a
// second file beside the first (gltf and its .bin), which need a regular file.
// `option` names the output option in messages ("-o").
std::string checkOutputFormat(const std::string& option, const std::string& path, const std::string& format,
                              const std::vector<std::string>& formats);

// Refuses to write over an input: throws when any of `outputs` is the same file as any of
// `inputs` (std::filesystem::equivalent; paths that do not exist yet are never inputs,
// empty paths are ignored).
void checkOutputsAreNotInputs(const std::string& option, const std::vector<std::string>& outputs,
                              const std::vector<std::string>& inputs);

// The files a format writes for `path`: `path`, and for gltf the .bin beside it.
std::vector<std::string> filesWritten(const std::string& path, const std::string& format);

}  // namespace kine::cli
