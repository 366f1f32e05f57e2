#pragma once
// What the osteomesh-cli commands share: the error exit, the strict option parser, the run of a
// recipe with its outputs, and the whole-number readers of the command line.
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "base/AtomicFile.h"
#include "base/Result.h"
#include "io/LabelMapFile.h"
#include "pipeline/Recipe.h"

namespace osteo::cli {

// This program's own path (the TetGen worker and a batch's rows run it again); "" if unknown.
std::string selfExecutable();

// Prints the error on one line; returns the exit status (2 bad input or I/O, 130 cancelled, 1 internal).
int fail(const Error& e);

// The options of a command, and exactly `positional` arguments (else the usage line as the error).
Result<Args> parseOr(const Argv& argv, const std::set<std::string>& options, const std::set<std::string>& switches,
                     size_t positional, const char* usage);

// Voxel indices or sizes typed as "i,j,k,...": whole numbers, none beyond what a grid can hold.
Result<std::vector<int64_t>> wholeNumbers(const std::string& text, size_t count, const std::string& what);
// --bits of a label map written: 8 (default) or 16.
Result<int> labelBits(const Args& a);
// --formats inp,msh,...: the ids as given (checked against the export table when the run starts).
std::vector<std::string> formatList(const std::string& text);
// --NAME as a label value 1..255 (`fallback` when not given).
Result<uint8_t> labelValue(const Args& a, const std::string& name, const std::string& fallback);

// Applies --set, runs the recipe, compares with a truth if given, writes the label map, the report
// and the recipe (--save-recipe). Every option, output folder and the truth are checked before the
// run, so a typo never costs a whole segmentation and a failed run writes nothing. `labels`: the
// recipe's label map already read (consumed); `staged`: files the caller staged, committed with the
// run's own.
int execute(pipeline::Recipe recipe, const Args& a, io::LabelMap* labels = nullptr, FileSet* staged = nullptr);

}  // namespace osteo::cli
