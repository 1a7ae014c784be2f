/* Shared pieces of the gltfanim command-line tool (tools/). */
#ifndef GA_CLI_H
#define GA_CLI_H

#include <stdio.h>
#include "gltfanim.h"

/* Exit codes of every subcommand. */
enum { CLI_OK = 0, CLI_INVALID_INPUT = 1, CLI_USAGE = 2 };

/* Subcommands: argv[0] is the subcommand name. Each returns an exit code. */
int cli_inspect(int argc, char** argv);    /* cli_inspect.c */
int cli_sample(int argc, char** argv);     /* cli_sample.c */
int cli_validate(int argc, char** argv);   /* cli_validate.c */
int cli_demo(int argc, char** argv);       /* cli_demo.c */
int cli_play(int argc, char** argv);       /* cli_play.c */

/* Loads `path`; prints every error diagnostic to stderr as "error: CODE at POINTER: message" (or
 * "at offset N") and, when `warnings` is set, warnings as "warning: ...". Returns CLI_OK or
 * CLI_INVALID_INPUT. `options` may be NULL. */
int cli_load(const char* path, const ga_load_options* options, int warnings, ga_document** out);

/* 1 when colour may be used on `stream` (a TTY and NO_COLOR unset). */
int cli_use_color(FILE* stream);

/* Writes s[0..length) as a JSON string literal with quotes and escapes. */
void cli_json_string(FILE* out, const char* s, size_t length);

/* Prints a float with %.9g, writing non-finite values as null (JSON has no NaN). */
void cli_json_float(FILE* out, double value);

/* Parses a whole string as a number; returns 0 on failure. */
int cli_parse_double(const char* text, double* out);

#endif
