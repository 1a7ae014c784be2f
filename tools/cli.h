/* Shared pieces of the gltfanim command-line tool (tools/). */
#ifndef GA_CLI_H
#define GA_CLI_H

#include <stdint.h>
#include <stdio.h>
#include "gltfanim.h"

/* Exit codes of every subcommand. */
enum { CLI_OK = 0, CLI_INVALID_INPUT = 1, CLI_USAGE = 2 };

/* Subcommands: argv[0] is the subcommand name. Each returns an exit code. */
int cli_inspect(int argc, char** argv);  /* cli_inspect.c */
int cli_sample(int argc, char** argv);   /* cli_sample.c */
int cli_validate(int argc, char** argv); /* cli_validate.c */
int cli_demo(int argc, char** argv);     /* cli_demo.c */
int cli_play(int argc, char** argv);     /* cli_play.c */
int cli_diff(int argc, char** argv);     /* cli_diff.c */
int cli_plot(int argc, char** argv);     /* cli_plot.c */
int cli_optimize(int argc, char** argv); /* cli_optimize.c */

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

/* [v0,v1,...] with cli_json_float. */
void cli_json_floats(FILE* out, const float* values, size_t count);
void cli_json_doubles(FILE* out, const double* values, size_t count);
/* A name as a JSON string, "" when absent (the CLI's convention for absent names). */
void cli_json_name(FILE* out, ga_string name);

/* The pose output of docs/SAMPLE_FORMAT.md, shared by `sample` and `play`:
 * cli_json_nodes writes the "nodes" array: every glTF node in index order with node, name, parent
 * (-1 for roots), translation, rotation, scale from `pose`, world (16 numbers per rig slot in `world`:
 * ga_pose_world_f64 output, or the float pass widened) and weights when its mesh has morph targets.
 * cli_json_skin writes one "skins" entry: skin, joints and joint_matrices (16 per joint in `joints`,
 * e.g. ga_skin_joint_matrices_f64 output). */
void cli_json_nodes(FILE* out, const ga_document* doc, const ga_rig* rig, const ga_pose* pose, const double* world);
void cli_json_skin(FILE* out, const ga_document* doc, uint32_t skin, const double* joints);

/* Parses a whole string as a number; returns 0 on failure. */
int cli_parse_double(const char* text, double* out);

/* ---- argument parsing shared by every verb (getopt_long) ---------------------------------------
 * A verb declares its options as a `struct option` table and a short-option string that starts with
 * ':' (so a missing value is told apart from an unknown option), calls cli_getopt in a loop and hands
 * '?' and ':' results to cli_getopt_error. Every usage error is one line on stderr:
 *   gltfanim VERB: MESSAGE; try 'gltfanim VERB --help'
 * and exit status CLI_USAGE. */
struct option;

/* getopt_long over argv[0..argc) (argv[0] is the verb); the first call of a verb resets the parser.
 * Returns the option's value, -1 at the end of the options (then argv[cli_optind()...] are the
 * operands). Messages of getopt itself are off. */
int cli_getopt(int argc, char** argv, const char* short_options, const struct option* long_options, int* first_call);
int cli_optind(void);
const char* cli_optarg(void);

/* The one-line usage error above (printf-style message); returns CLI_USAGE. */
int cli_usage(const char* verb, const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* The usage error of a '?' (unknown option) or ':' (missing value) result of cli_getopt. */
int cli_getopt_error(const char* verb, int result, char** argv);

/* Exactly one operand (FILE) after the options: sets *out, else a usage error. */
int cli_one_operand(const char* verb, int argc, char** argv, const char** out);

/* A decimal number within [min, max] (finite; no hex, inf or nan). Else the usage error
 * "OPTION needs a number in [min, max], got 'TEXT'". */
int cli_number_option(const char* verb, const char* option, const char* text, double min, double max, double* out);
/* A non-negative decimal integer <= max. Else a usage error. */
int cli_count_option(const char* verb, const char* option, const char* text, unsigned long long max,
                     unsigned long long* out);

/* ---- -o FILE: the output written atomically -----------------------------------------------------
 * cli_output_begin points stdout at a new temporary file beside `path`; cli_output_end(code) makes it
 * `path` (rename, after a flush and fsync) when code is CLI_OK and every write succeeded, else removes
 * it and leaves `path` as it was. Returns the final code. With path NULL both do nothing. */
typedef struct cli_output {
    const char* path;
    char* temporary;  /* malloc'ed temporary name */
    int saved_stdout; /* dup of the original stdout, -1 when unused */
} cli_output;
int cli_output_begin(const char* verb, const char* path, cli_output* output);
int cli_output_end(const char* verb, cli_output* output, int code);

/* "0 'walk', 1 'run', 2 (unnamed)": the names of `count` objects (up to 20, then "... and N more"),
 * for "no such animation" errors. name(i) gives object i's name. */
void cli_print_names(FILE* out, uint32_t count, ga_string (*name)(const ga_document*, uint32_t),
                     const ga_document* doc);

/* An animation of `doc` by `text`: a name first ("2" may be a name), else a decimal index. Sets *out
 * and returns CLI_OK, or prints one usage line ("no animation 'TEXT' in WHERE ...; it has N: names",
 * "the file has" when where is NULL) and returns CLI_USAGE. */
int cli_find_animation(const char* verb, const ga_document* doc, const char* where, const char* text, int32_t* out);

#endif
