// medial_grasp_parser: the process in which libmedial_grasp_perception parses untrusted files
// (started by detail::run_isolated(); see parser_process.hpp for its command line).
#include "parser_process.hpp"

int main(int argc, char** argv) { return medial_grasp::detail::parser_process_main(argc, argv); }
