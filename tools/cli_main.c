/* gltfanim: the command-line entry point. Dispatches to one subcommand per tools/cli_*.c file. */
#include "cli.h"

#include <string.h>

typedef struct subcommand {
    const char* name;
    int (*run)(int argc, char** argv);
    const char* summary;
} subcommand;

static const subcommand subcommands[] = {
    {"inspect", cli_inspect, "Summarise a .gltf/.glb: scenes, node tree, meshes, skins, animations"},
    {"sample", cli_sample, "Sample animations at given times: local TRS, world/joint matrices, weights"},
    {"validate", cli_validate, "Check a file against the glTF 2.0 rules; exit 1 on errors"},
    {"play", cli_play, "Play and blend animations on the mixer (a scenario or --action layers)"},
    {"diff", cli_diff, "Compare two animations in world space (ACL's error metric); exit 1 over --max-error"},
    {"plot", cli_plot, "Draw an animation as SVG: curves per channel, trails, a diff overlay"},
    {"demo", cli_demo, "Write, reload and sample an animated cargo ship (a worked example)"},
};

enum { SUBCOMMAND_COUNT = sizeof subcommands / sizeof subcommands[0] };

static void print_usage(FILE* out) {
    fputs("Usage: gltfanim <command> [ARGUMENTS...] [OPTIONS...]\n"
          "       gltfanim --help | --version\n"
          "\n"
          "Commands:\n",
          out);
    for (size_t i = 0; i < SUBCOMMAND_COUNT; i++)
        fprintf(out, "  %-10s %s\n", subcommands[i].name, subcommands[i].summary);
    fputs("\n"
          "Options:\n"
          "  -h, --help     Show this help and exit\n"
          "  -V, --version  Print the version and exit\n"
          "\n"
          "Run 'gltfanim <command> --help' (or 'gltfanim help <command>') for the options of a command.\n"
          "\n"
          "Exit status:\n"
          "  0  success\n"
          "  1  invalid input (the file could not be loaded, or validation found errors)\n"
          "  2  usage error (unknown command or option, missing argument)\n",
          out);
}

static const subcommand* find_subcommand(const char* name) {
    for (size_t i = 0; i < SUBCOMMAND_COUNT; i++)
        if (strcmp(subcommands[i].name, name) == 0) return &subcommands[i];
    return NULL;
}

/* One line on stderr, as the verbs' usage errors: "gltfanim: MESSAGE 'ARGUMENT'; try 'gltfanim --help'".
 * `argument` may be NULL. */
static int usage_error(const char* message, const char* argument) {
    fprintf(stderr, "gltfanim: %s", message);
    if (argument) fprintf(stderr, " '%s'", argument);
    fputs("; try 'gltfanim --help'\n", stderr);
    return CLI_USAGE;
}

/* "gltfanim help [command]": the command's own --help. */
static int run_help(int argc, char** argv) {
    if (argc < 3) {
        print_usage(stdout);
        return CLI_OK;
    }
    const subcommand* command = find_subcommand(argv[2]);
    if (!command) return usage_error("unknown command", argv[2]);
    char help_flag[] = "--help";
    char* help_argv[] = {argv[2], help_flag, NULL};
    return command->run(2, help_argv);
}

/* Data goes to stdout: a failed write (a full disk, a closed pipe) must not look like success. */
static int finish(int code) {
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fputs("error: cannot write to standard output\n", stderr);
        return code == CLI_OK ? CLI_INVALID_INPUT : code;
    }
    return code;
}

static int dispatch(int argc, char** argv) {
    if (argc < 2) return usage_error("missing command", NULL);
    const char* first = argv[1];
    if (strcmp(first, "--help") == 0 || strcmp(first, "-h") == 0) {
        print_usage(stdout);
        return CLI_OK;
    }
    if (strcmp(first, "--version") == 0 || strcmp(first, "-V") == 0) {
        printf("gltfanim %s\n", ga_version());
        return CLI_OK;
    }
    if (strcmp(first, "help") == 0) return run_help(argc, argv);
    const subcommand* command = find_subcommand(first);
    if (command) return command->run(argc - 1, argv + 1);
    if (first[0] == '-') return usage_error("unknown option", first);
    return usage_error("unknown command", first);
}

int main(int argc, char** argv) { return finish(dispatch(argc, argv)); }
