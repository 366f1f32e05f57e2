#pragma once
// ITK, VTK and GDCM print warnings and errors of their own on stderr beside ours (a user sees two
// or five lines for one problem). Their failures reach us as exceptions, return codes or VTK error
// events, and we report them in our words; their own printing is turned off once at start-up.
namespace osteo::io {

void quietLibraries();

}  // namespace osteo::io
