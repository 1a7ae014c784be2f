/* gltfanim play: runs a playback scenario (format gltfanim-play/1, ../shared/tools/PLAY_FORMAT.md) on
 * the library's mixer and prints the pose after the updates (JSON or a table). The scenario JSON is
 * read with jsmn directly: it is a CLI input format, so the library exposes no JSON API for it. A bad
 * scenario exits 2 with the JSON pointer of the bad field. */
#define JSMN_STATIC
#define JSMN_PARENT_LINKS
#define JSMN_STRICT
#include <jsmn.h>

#include "cli.h"

#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { POINTER_MAX = 512 };

typedef enum play_op {
    OP_PLAY,
    OP_STOP,
    OP_RESET,
    OP_PAUSE,
    OP_RESUME,
    OP_SET_TIME,
    OP_SET_WEIGHT,
    OP_SET_TIME_SCALE,
    OP_SET_LOOP,
    OP_FADE_IN,
    OP_FADE_OUT,
    OP_CROSS_FADE_TO,
    OP_WARP,
    OP_HALT,
    OP_SYNC_WITH,
    OP_COUNT
} play_op;

static const char* const op_names[OP_COUNT] = {"play",     "stop",          "reset",          "pause",    "resume",
                                               "set_time", "set_weight",    "set_time_scale", "set_loop", "fade_in",
                                               "fade_out", "cross_fade_to", "warp",           "halt",     "sync_with"};

typedef struct play_action {
    char* name;
    uint32_t animation;
    double weight, time_scale, time, start_at, reference_time;
    int has_start_at, clamp, additive, playing, has_mask;
    ga_loop_mode loop;
    uint32_t repetitions;
    uint32_t* mask_nodes;
    uint32_t mask_node_count;
    uint32_t* mask_exclude;
    uint32_t mask_exclude_count;
} play_action;

typedef struct play_command {
    double at, value, duration, from, to;
    uint32_t action, target;
    play_op op;
    ga_loop_mode loop;
    uint32_t repetitions;
    int warp;
    size_t order;
} play_command;

typedef struct play_scenario {
    play_action* actions;
    size_t action_count;
    play_command* commands;
    size_t command_count;
    double time_scale;
    double* deltas;
    size_t delta_count;
    uint32_t sample_every;
} play_scenario;

typedef enum play_format { PLAY_JSON, PLAY_TABLE } play_format;

typedef struct play_options {
    const char* path;
    const char* script;
    const char* output;
    play_format format;
    const char** quick_actions;
    size_t quick_action_count;
    double dt;
    long count;
    long sample_every;
    double time_scale;
} play_options;

/* ================================================================================================
 * Scenario parsing (jsmn tokens, JSON pointers for errors)
 * ============================================================================================== */

typedef struct parser {
    const char* text;
    jsmntok_t* tokens;
    int count;
    const ga_document* doc;
    char pointer[POINTER_MAX];
    size_t pointer_length;
    int failed;
} parser;

static int fail(parser* p, const char* message) {
    if (!p->failed) {
        fprintf(stderr, "error: scenario at %s: %s\n", p->pointer_length ? p->pointer : "(root)", message);
        p->failed = 1;
    }
    return -1;
}

/* Appends "/segment" (escaped per RFC 6901) to the pointer; returns the previous length. */
static size_t pointer_push(parser* p, const char* segment, size_t length) {
    const size_t saved = p->pointer_length;
    size_t n = saved < POINTER_MAX ? saved : POINTER_MAX - 1; /* bounded, so GCC can prove every store */
    if (n + 1 < POINTER_MAX) p->pointer[n++] = '/';
    for (size_t i = 0; i < length && n + 3 < POINTER_MAX; i++) {
        if (segment[i] == '~' || segment[i] == '/') {
            p->pointer[n++] = '~';
            p->pointer[n++] = segment[i] == '~' ? '0' : '1';
        } else {
            p->pointer[n++] = segment[i];
        }
    }
    p->pointer[n] = '\0';
    p->pointer_length = n;
    return saved;
}

static size_t pointer_push_index(parser* p, size_t index) {
    char digits[24];
    int n = snprintf(digits, sizeof digits, "%zu", index);
    return pointer_push(p, digits, (size_t)n);
}

static void pointer_pop(parser* p, size_t saved) {
    p->pointer_length = saved;
    p->pointer[saved] = '\0';
}

/* Index of the token after the subtree of token i. */
static int skip(const parser* p, int i) {
    int pending = 1;
    while (pending > 0 && i < p->count) {
        const jsmntok_t* t = &p->tokens[i];
        pending--;
        if (t->type == JSMN_OBJECT) pending += 2 * t->size;
        else if (t->type == JSMN_ARRAY) pending += t->size;
        i++;
    }
    return i;
}

static int token_equals(const parser* p, int i, const char* s) {
    const jsmntok_t* t = &p->tokens[i];
    size_t length = (size_t)(t->end - t->start);
    return t->type == JSMN_STRING && strlen(s) == length && memcmp(p->text + t->start, s, length) == 0;
}

static int is_null(const parser* p, int i) {
    return p->tokens[i].type == JSMN_PRIMITIVE && p->text[p->tokens[i].start] == 'n';
}

static int get_number(parser* p, int i, double* out) {
    const jsmntok_t* t = &p->tokens[i];
    char buffer[64];
    size_t length = (size_t)(t->end - t->start);
    if (t->type != JSMN_PRIMITIVE || length == 0 || length >= sizeof buffer) return fail(p, "must be a number");
    memcpy(buffer, p->text + t->start, length);
    buffer[length] = '\0';
    if (!cli_parse_double(buffer, out) || !isfinite(*out)) return fail(p, "must be a number");
    return 0;
}

static int get_bool(parser* p, int i, int* out) {
    const jsmntok_t* t = &p->tokens[i];
    if (t->type == JSMN_PRIMITIVE && p->text[t->start] == 't') *out = 1;
    else if (t->type == JSMN_PRIMITIVE && p->text[t->start] == 'f') *out = 0;
    else return fail(p, "must be true or false");
    return 0;
}

static int get_integer(parser* p, int i, double minimum, double maximum, uint32_t* out) {
    double value;
    if (get_number(p, i, &value) != 0) return -1;
    if (value != floor(value) || value < minimum || value > maximum) return fail(p, "must be an integer in range");
    *out = (uint32_t)value;
    return 0;
}

static void put_utf8(char* out, size_t* n, uint32_t c) {
    if (c < 0x80) out[(*n)++] = (char)c;
    else if (c < 0x800) out[(*n)++] = (char)(0xC0 | (c >> 6)), out[(*n)++] = (char)(0x80 | (c & 0x3F));
    else if (c < 0x10000)
        out[(*n)++] = (char)(0xE0 | (c >> 12)), out[(*n)++] = (char)(0x80 | ((c >> 6) & 0x3F)),
        out[(*n)++] = (char)(0x80 | (c & 0x3F));
    else
        out[(*n)++] = (char)(0xF0 | (c >> 18)), out[(*n)++] = (char)(0x80 | ((c >> 12) & 0x3F)),
        out[(*n)++] = (char)(0x80 | ((c >> 6) & 0x3F)), out[(*n)++] = (char)(0x80 | (c & 0x3F));
}

static uint32_t hex4(const char* s) {
    uint32_t v = 0;
    for (int i = 0; i < 4; i++) {
        char c = s[i];
        v = v * 16 + (uint32_t)(c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10);
    }
    return v;
}

/* The decoded string of token i (malloc'd, NUL-terminated; *length without the NUL). */
static char* get_string(parser* p, int i, size_t* out_length) {
    const jsmntok_t* t = &p->tokens[i];
    if (t->type != JSMN_STRING) {
        fail(p, "must be a string");
        return NULL;
    }
    const char* s = p->text + t->start;
    size_t length = (size_t)(t->end - t->start), n = 0;
    char* out = (char*)malloc(length + 1);
    if (!out) {
        fail(p, "out of memory");
        return NULL;
    }
    for (size_t k = 0; k < length; k++) {
        if (s[k] != '\\') {
            out[n++] = s[k];
            continue;
        }
        char e = s[++k];
        switch (e) {
        case 'b': out[n++] = '\b'; break;
        case 'f': out[n++] = '\f'; break;
        case 'n': out[n++] = '\n'; break;
        case 'r': out[n++] = '\r'; break;
        case 't': out[n++] = '\t'; break;
        case 'u': {
            uint32_t c = hex4(s + k + 1);
            k += 4;
            if (c >= 0xD800 && c < 0xDC00 && k + 6 < length + 1 && s[k + 1] == '\\' && s[k + 2] == 'u') {
                uint32_t low = hex4(s + k + 3);
                if (low >= 0xDC00 && low < 0xE000) {
                    c = 0x10000 + ((c - 0xD800) << 10) + (low - 0xDC00);
                    k += 6;
                }
            }
            put_utf8(out, &n, c); /* 6 escaped bytes always cover the at most 4 written */
            break;
        }
        default: out[n++] = e; break;
        }
    }
    out[n] = '\0';
    if (out_length) *out_length = n;
    return out;
}

/* An animation index or exact, unique name. */
static int get_animation(parser* p, int i, uint32_t* out) {
    const ga_document* doc = p->doc;
    if (p->tokens[i].type == JSMN_PRIMITIVE) {
        if (get_integer(p, i, 0, (double)UINT32_MAX, out) != 0) return -1;
        if (*out >= doc->animation_count) return fail(p, "no such animation");
        return 0;
    }
    size_t length;
    char* name = get_string(p, i, &length);
    if (!name) return -1;
    uint32_t hits = 0;
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        const ga_string* n = &doc->animations[a].name;
        if (n->length == length && memcmp(n->data, name, length) == 0) *out = a, hits++;
    }
    free(name);
    if (hits != 1) return fail(p, hits ? "animation name matches several animations" : "no animation of that name");
    return 0;
}

static int get_node(parser* p, int i, uint32_t* out) {
    const ga_document* doc = p->doc;
    if (p->tokens[i].type == JSMN_PRIMITIVE) {
        if (get_integer(p, i, 0, (double)UINT32_MAX, out) != 0) return -1;
        if (*out >= doc->node_count) return fail(p, "no such node");
        return 0;
    }
    size_t length;
    char* name = get_string(p, i, &length);
    if (!name) return -1;
    uint32_t hits = 0;
    for (uint32_t n = 0; n < doc->node_count; n++) {
        const ga_string* s = &doc->nodes[n].name;
        if (s->length == length && memcmp(s->data, name, length) == 0) *out = n, hits++;
    }
    free(name);
    if (hits != 1) return fail(p, hits ? "node name matches several nodes" : "no node of that name");
    return 0;
}

static int get_loop(parser* p, int i, ga_loop_mode* out) {
    if (token_equals(p, i, "once")) *out = GA_LOOP_ONCE;
    else if (token_equals(p, i, "repeat")) *out = GA_LOOP_REPEAT;
    else if (token_equals(p, i, "pingpong")) *out = GA_LOOP_PINGPONG;
    else return fail(p, "must be \"once\", \"repeat\" or \"pingpong\"");
    return 0;
}

static int get_repetitions(parser* p, int i, uint32_t* out) {
    if (is_null(p, i)) {
        *out = GA_REPEAT_FOREVER;
        return 0;
    }
    return get_integer(p, i, 1, 4294967294.0, out);
}

static int get_node_list(parser* p, int i, uint32_t** out, uint32_t* out_count) {
    if (p->tokens[i].type != JSMN_ARRAY) return fail(p, "must be an array");
    uint32_t count = (uint32_t)p->tokens[i].size;
    *out = (uint32_t*)calloc(count ? count : 1, sizeof(uint32_t));
    if (!*out) return fail(p, "out of memory");
    *out_count = count;
    int k = i + 1;
    for (uint32_t e = 0; e < count; e++) {
        size_t saved = pointer_push_index(p, e);
        if (get_node(p, k, &(*out)[e]) != 0) return -1;
        pointer_pop(p, saved);
        k = skip(p, k);
    }
    return 0;
}

/* Calls `field(p, key_token, value_token, user)` for every member of object i; unknown keys are the
 * callback's to reject. */
typedef int (*member_fn)(parser* p, int key, int value, void* user);

static int each_member(parser* p, int i, member_fn field, void* user) {
    if (p->tokens[i].type != JSMN_OBJECT) return fail(p, "must be an object");
    int members = p->tokens[i].size, k = i + 1;
    for (int m = 0; m < members; m++) {
        const jsmntok_t* key = &p->tokens[k];
        size_t saved = pointer_push(p, p->text + key->start, (size_t)(key->end - key->start));
        if (field(p, k, k + 1, user) != 0) return -1;
        pointer_pop(p, saved);
        k = skip(p, k + 1);
    }
    return 0;
}

static int parse_mask_member(parser* p, int key, int value, void* user) {
    play_action* a = (play_action*)user;
    if (token_equals(p, key, "nodes")) return get_node_list(p, value, &a->mask_nodes, &a->mask_node_count);
    if (token_equals(p, key, "exclude")) return get_node_list(p, value, &a->mask_exclude, &a->mask_exclude_count);
    return fail(p, "unknown field");
}

typedef struct action_parse {
    play_action* action;
    int has_name, has_animation, has_reference_time;
} action_parse;

static int parse_action_member(parser* p, int key, int value, void* user) {
    action_parse* ap = (action_parse*)user;
    play_action* a = ap->action;
    if (token_equals(p, key, "name")) {
        free(a->name);
        a->name = get_string(p, value, NULL);
        if (!a->name) return -1;
        if (!a->name[0]) return fail(p, "must not be empty");
        ap->has_name = 1;
        return 0;
    }
    if (token_equals(p, key, "animation")) {
        ap->has_animation = 1;
        return get_animation(p, value, &a->animation);
    }
    if (token_equals(p, key, "weight")) return get_number(p, value, &a->weight);
    if (token_equals(p, key, "time_scale")) return get_number(p, value, &a->time_scale);
    if (token_equals(p, key, "time")) return get_number(p, value, &a->time);
    if (token_equals(p, key, "loop")) return get_loop(p, value, &a->loop);
    if (token_equals(p, key, "repetitions")) return get_repetitions(p, value, &a->repetitions);
    if (token_equals(p, key, "clamp_when_finished")) return get_bool(p, value, &a->clamp);
    if (token_equals(p, key, "playing")) return get_bool(p, value, &a->playing);
    if (token_equals(p, key, "start_at")) {
        if (is_null(p, value)) return a->has_start_at = 0;
        a->has_start_at = 1;
        return get_number(p, value, &a->start_at);
    }
    if (token_equals(p, key, "blend")) {
        if (token_equals(p, value, "normal")) a->additive = 0;
        else if (token_equals(p, value, "additive")) a->additive = 1;
        else return fail(p, "must be \"normal\" or \"additive\"");
        return 0;
    }
    if (token_equals(p, key, "reference_time")) {
        ap->has_reference_time = 1;
        return get_number(p, value, &a->reference_time);
    }
    if (token_equals(p, key, "mask")) {
        if (is_null(p, value)) return 0;
        a->has_mask = 1;
        return each_member(p, value, parse_mask_member, a);
    }
    return fail(p, "unknown field");
}

static void action_defaults(play_action* a) {
    memset(a, 0, sizeof *a);
    a->weight = 1;
    a->time_scale = 1;
    a->loop = GA_LOOP_REPEAT;
    a->repetitions = GA_REPEAT_FOREVER;
    a->playing = 1;
}

static int find_action(const play_scenario* s, const char* name, uint32_t* out) {
    for (size_t i = 0; i < s->action_count; i++)
        if (strcmp(s->actions[i].name, name) == 0) {
            *out = (uint32_t)i;
            return 1;
        }
    return 0;
}

static int parse_actions(parser* p, int i, play_scenario* s) {
    if (p->tokens[i].type != JSMN_ARRAY) return fail(p, "must be an array");
    size_t count = (size_t)p->tokens[i].size;
    s->actions = (play_action*)calloc(count ? count : 1, sizeof(play_action));
    if (!s->actions) return fail(p, "out of memory");
    int k = i + 1;
    for (size_t e = 0; e < count; e++) {
        size_t saved = pointer_push_index(p, e);
        action_parse ap = {&s->actions[e], 0, 0, 0};
        action_defaults(ap.action);
        s->action_count = e + 1;
        if (each_member(p, k, parse_action_member, &ap) != 0) return -1;
        if (!ap.has_name) return fail(p, "missing \"name\"");
        if (!ap.has_animation) return fail(p, "missing \"animation\"");
        if (ap.has_reference_time && !ap.action->additive) return fail(p, "reference_time needs blend \"additive\"");
        uint32_t existing;
        s->action_count = e;
        if (find_action(s, ap.action->name, &existing)) return fail(p, "duplicate action name");
        s->action_count = e + 1;
        pointer_pop(p, saved);
        k = skip(p, k);
    }
    return 0;
}

/* Fields each command may have (besides at, action, do). */
static int command_field_allowed(play_op op, const parser* p, int key) {
    switch (op) {
    case OP_SET_TIME:
    case OP_SET_WEIGHT:
    case OP_SET_TIME_SCALE: return token_equals(p, key, "value");
    case OP_SET_LOOP: return token_equals(p, key, "loop") || token_equals(p, key, "repetitions");
    case OP_FADE_IN:
    case OP_FADE_OUT:
    case OP_HALT: return token_equals(p, key, "duration");
    case OP_CROSS_FADE_TO:
        return token_equals(p, key, "target") || token_equals(p, key, "duration") || token_equals(p, key, "warp");
    case OP_WARP: return token_equals(p, key, "from") || token_equals(p, key, "to") || token_equals(p, key, "duration");
    case OP_SYNC_WITH: return token_equals(p, key, "target");
    default: return 0;
    }
}

typedef struct command_parse {
    play_command* command;
    const play_scenario* scenario;
    unsigned seen; /* bit per field: at action value loop duration target from to */
} command_parse;

enum {
    SEEN_AT = 1,
    SEEN_ACTION = 2,
    SEEN_VALUE = 4,
    SEEN_LOOP = 8,
    SEEN_DURATION = 16,
    SEEN_TARGET = 32,
    SEEN_FROM = 64,
    SEEN_TO = 128
};

static int get_action_ref(parser* p, int i, const play_scenario* s, uint32_t* out) {
    char* name = get_string(p, i, NULL);
    if (!name) return -1;
    int found = find_action(s, name, out);
    free(name);
    return found ? 0 : fail(p, "unknown action");
}

static int parse_command_member(parser* p, int key, int value, void* user) {
    command_parse* cp = (command_parse*)user;
    play_command* c = cp->command;
    if (token_equals(p, key, "do")) return 0; /* read first */
    if (token_equals(p, key, "at")) return cp->seen |= SEEN_AT, get_number(p, value, &c->at);
    if (token_equals(p, key, "action"))
        return cp->seen |= SEEN_ACTION, get_action_ref(p, value, cp->scenario, &c->action);
    if (!command_field_allowed(c->op, p, key)) return fail(p, "unknown field for this command");
    if (token_equals(p, key, "value")) return cp->seen |= SEEN_VALUE, get_number(p, value, &c->value);
    if (token_equals(p, key, "loop")) return cp->seen |= SEEN_LOOP, get_loop(p, value, &c->loop);
    if (token_equals(p, key, "repetitions")) return get_repetitions(p, value, &c->repetitions);
    if (token_equals(p, key, "duration")) return cp->seen |= SEEN_DURATION, get_number(p, value, &c->duration);
    if (token_equals(p, key, "target"))
        return cp->seen |= SEEN_TARGET, get_action_ref(p, value, cp->scenario, &c->target);
    if (token_equals(p, key, "warp")) return get_bool(p, value, &c->warp);
    if (token_equals(p, key, "from")) return cp->seen |= SEEN_FROM, get_number(p, value, &c->from);
    if (token_equals(p, key, "to")) return cp->seen |= SEEN_TO, get_number(p, value, &c->to);
    return fail(p, "unknown field");
}

static unsigned required_fields(play_op op) {
    switch (op) {
    case OP_SET_TIME:
    case OP_SET_WEIGHT:
    case OP_SET_TIME_SCALE: return SEEN_VALUE;
    case OP_SET_LOOP: return SEEN_LOOP;
    case OP_FADE_IN:
    case OP_FADE_OUT:
    case OP_HALT: return SEEN_DURATION;
    case OP_CROSS_FADE_TO: return SEEN_TARGET | SEEN_DURATION;
    case OP_WARP: return SEEN_FROM | SEEN_TO | SEEN_DURATION;
    case OP_SYNC_WITH: return SEEN_TARGET;
    default: return 0;
    }
}

static int parse_command(parser* p, int i, play_scenario* s, play_command* c) {
    if (p->tokens[i].type != JSMN_OBJECT) return fail(p, "must be an object");
    memset(c, 0, sizeof *c);
    c->repetitions = GA_REPEAT_FOREVER;
    int members = p->tokens[i].size, k = i + 1, found = 0;
    for (int m = 0; m < members; m++, k = skip(p, k + 1)) {
        if (!token_equals(p, k, "do")) continue;
        size_t saved = pointer_push(p, "do", 2);
        for (int op = 0; op < OP_COUNT; op++)
            if (token_equals(p, k + 1, op_names[op])) c->op = (play_op)op, found = 1;
        if (!found) return fail(p, "unknown command");
        pointer_pop(p, saved);
    }
    if (!found) return fail(p, "missing \"do\"");
    command_parse cp = {c, s, 0};
    if (each_member(p, i, parse_command_member, &cp) != 0) return -1;
    if (!(cp.seen & SEEN_AT)) return fail(p, "missing \"at\"");
    if (!(cp.seen & SEEN_ACTION)) return fail(p, "missing \"action\"");
    unsigned required = required_fields(c->op);
    if ((cp.seen & required) != required) return fail(p, "a required field of this command is missing");
    return 0;
}

static int compare_commands(const void* a, const void* b) {
    const play_command* x = (const play_command*)a;
    const play_command* y = (const play_command*)b;
    if (x->at != y->at) return x->at < y->at ? -1 : 1;
    return x->order < y->order ? -1 : x->order > y->order;
}

static int parse_commands(parser* p, int i, play_scenario* s) {
    if (p->tokens[i].type != JSMN_ARRAY) return fail(p, "must be an array");
    size_t count = (size_t)p->tokens[i].size;
    s->commands = (play_command*)calloc(count ? count : 1, sizeof(play_command));
    if (!s->commands) return fail(p, "out of memory");
    int k = i + 1;
    for (size_t e = 0; e < count; e++) {
        size_t saved = pointer_push_index(p, e);
        if (parse_command(p, k, s, &s->commands[e]) != 0) return -1;
        s->commands[e].order = e;
        s->command_count = e + 1;
        pointer_pop(p, saved);
        k = skip(p, k);
    }
    qsort(s->commands, s->command_count, sizeof *s->commands, compare_commands);
    return 0;
}

typedef struct updates_parse {
    play_scenario* scenario;
    double dt;
    uint32_t count;
    int has_dt, has_count;
} updates_parse;

static int parse_updates_member(parser* p, int key, int value, void* user) {
    updates_parse* up = (updates_parse*)user;
    if (token_equals(p, key, "dt")) {
        up->has_dt = 1;
        if (get_number(p, value, &up->dt) != 0) return -1;
        return up->dt >= 0 ? 0 : fail(p, "must be >= 0");
    }
    if (token_equals(p, key, "count")) return up->has_count = 1, get_integer(p, value, 1, 100000000.0, &up->count);
    return fail(p, "unknown field");
}

static int parse_updates(parser* p, int i, play_scenario* s) {
    if (p->tokens[i].type == JSMN_ARRAY) {
        size_t count = (size_t)p->tokens[i].size;
        if (!count) return fail(p, "must not be empty");
        s->deltas = (double*)calloc(count, sizeof(double));
        if (!s->deltas) return fail(p, "out of memory");
        for (size_t e = 0; e < count; e++) {
            size_t saved = pointer_push_index(p, e);
            if (get_number(p, i + 1 + (int)e, &s->deltas[e]) != 0) return -1;
            if (s->deltas[e] < 0) return fail(p, "must be >= 0");
            pointer_pop(p, saved);
        }
        s->delta_count = count;
        return 0;
    }
    updates_parse up = {s, 0, 0, 0, 0};
    if (each_member(p, i, parse_updates_member, &up) != 0) return -1;
    if (!up.has_dt || !up.has_count) return fail(p, "needs \"dt\" and \"count\"");
    s->deltas = (double*)calloc(up.count, sizeof(double));
    if (!s->deltas) return fail(p, "out of memory");
    for (uint32_t e = 0; e < up.count; e++) s->deltas[e] = up.dt;
    s->delta_count = up.count;
    return 0;
}

static int parse_scenario_text(parser* p, play_scenario* s) {
    int root = 0;
    if (p->tokens[root].type != JSMN_OBJECT) return fail(p, "the scenario must be a JSON object");
    /* actions first: commands refer to them by name */
    int members = p->tokens[root].size, k = root + 1, actions = -1, commands = -1, updates = -1;
    s->time_scale = 1;
    s->sample_every = 1;
    for (int m = 0; m < members; m++, k = skip(p, k + 1)) {
        const jsmntok_t* key = &p->tokens[k];
        size_t saved = pointer_push(p, p->text + key->start, (size_t)(key->end - key->start));
        int value = k + 1;
        if (token_equals(p, k, "format")) {
            if (!token_equals(p, value, "gltfanim-play/1")) return fail(p, "must be \"gltfanim-play/1\"");
        } else if (token_equals(p, k, "asset") || token_equals(p, k, "description")) {
            if (p->tokens[value].type != JSMN_STRING) return fail(p, "must be a string");
        } else if (token_equals(p, k, "actions")) {
            actions = value;
        } else if (token_equals(p, k, "commands")) {
            commands = value;
        } else if (token_equals(p, k, "updates")) {
            updates = value;
        } else if (token_equals(p, k, "time_scale")) {
            if (get_number(p, value, &s->time_scale) != 0) return -1;
        } else if (token_equals(p, k, "sample_every")) {
            if (get_integer(p, value, 1, 100000000.0, &s->sample_every) != 0) return -1;
        } else {
            return fail(p, "unknown field");
        }
        pointer_pop(p, saved);
    }
    if (actions < 0) return fail(p, "missing \"actions\"");
    if (updates < 0) return fail(p, "missing \"updates\"");
    size_t saved = pointer_push(p, "actions", 7);
    if (parse_actions(p, actions, s) != 0) return -1;
    pointer_pop(p, saved);
    if (commands >= 0) {
        saved = pointer_push(p, "commands", 8);
        if (parse_commands(p, commands, s) != 0) return -1;
        pointer_pop(p, saved);
    }
    saved = pointer_push(p, "updates", 7);
    if (parse_updates(p, updates, s) != 0) return -1;
    pointer_pop(p, saved);
    return 0;
}

static void free_scenario(play_scenario* s) {
    for (size_t i = 0; i < s->action_count; i++) {
        free(s->actions[i].name);
        free(s->actions[i].mask_nodes);
        free(s->actions[i].mask_exclude);
    }
    free(s->actions);
    free(s->commands);
    free(s->deltas);
    memset(s, 0, sizeof *s);
}

static char* read_text_file(const char* path, size_t* out_size) {
    FILE* f = fopen(path, "rb");
    if (!f) return NULL;
    size_t capacity = 4096, size = 0;
    char* text = (char*)malloc(capacity);
    while (text) {
        size_t n = fread(text + size, 1, capacity - size, f);
        size += n;
        if (size < capacity) break;
        char* grown = capacity < (size_t)1 << 30 ? (char*)realloc(text, capacity * 2) : NULL;
        if (!grown) {
            free(text);
            text = NULL;
            break;
        }
        text = grown;
        capacity *= 2;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(text);
        return NULL;
    }
    *out_size = size;
    return text;
}

/* CLI_OK, CLI_USAGE (a bad scenario) or CLI_INVALID_INPUT (unreadable). */
static int load_scenario(const char* path, const ga_document* doc, play_scenario* s) {
    size_t size = 0;
    char* text = read_text_file(path, &size);
    if (!text) {
        fprintf(stderr, "error: cannot read scenario '%s'\n", path);
        return CLI_INVALID_INPUT;
    }
    jsmn_parser jp;
    jsmn_init(&jp);
    int count = jsmn_parse(&jp, text, size, NULL, 0);
    parser p;
    memset(&p, 0, sizeof p);
    p.text = text;
    p.doc = doc;
    int code = CLI_USAGE;
    if (count <= 0) {
        fprintf(stderr, "error: scenario '%s' is not valid JSON\n", path);
        free(text);
        return CLI_USAGE;
    }
    p.tokens = (jsmntok_t*)calloc((size_t)count, sizeof(jsmntok_t));
    p.count = count;
    jsmn_init(&jp);
    if (!p.tokens || jsmn_parse(&jp, text, size, p.tokens, (unsigned)count) != count) {
        fprintf(stderr, "error: scenario '%s' is not valid JSON\n", path);
    } else if (parse_scenario_text(&p, s) == 0) {
        code = CLI_OK;
    }
    free(p.tokens);
    free(text);
    return code;
}

/* ================================================================================================
 * Quick form: --action SPEC (ANIMATION[:key=value,...]) --dt D --count N
 * ============================================================================================== */

static int quick_fail(const char* spec, const char* message) {
    fprintf(stderr, "error: --action '%s': %s\n", spec, message);
    return CLI_USAGE;
}

static int quick_number(const char* spec, const char* text, double* out) {
    if (!cli_parse_double(text, out) || !isfinite(*out)) return quick_fail(spec, "bad number");
    return CLI_OK;
}

static int quick_action(const char* spec, const ga_document* doc, play_scenario* s, size_t index) {
    play_action* a = &s->actions[index];
    action_defaults(a);
    char* copy = strdup(spec);
    if (!copy) return quick_fail(spec, "out of memory");
    char* options = strchr(copy, ':');
    if (options) *options++ = '\0';
    int code = CLI_OK, found = 0;
    char* end = NULL;
    unsigned long number = strtoul(copy, &end, 10);
    if (copy[0] >= '0' && copy[0] <= '9' && *end == '\0' && number < doc->animation_count) {
        a->animation = (uint32_t)number, found = 1;
    } else {
        for (uint32_t i = 0; i < doc->animation_count && !found; i++)
            if (strcmp(doc->animations[i].name.data, copy) == 0) a->animation = i, found = 1;
    }
    if (!found) code = quick_fail(spec, "no such animation");
    char name[64];
    snprintf(name, sizeof name, "%s", copy);
    for (char* field = options ? strtok(options, ",") : NULL; field && code == CLI_OK; field = strtok(NULL, ",")) {
        char* value = strchr(field, '=');
        if (!value) {
            code = quick_fail(spec, "expected key=value");
            break;
        }
        *value++ = '\0';
        if (strcmp(field, "weight") == 0) code = quick_number(spec, value, &a->weight);
        else if (strcmp(field, "time_scale") == 0) code = quick_number(spec, value, &a->time_scale);
        else if (strcmp(field, "time") == 0) code = quick_number(spec, value, &a->time);
        else if (strcmp(field, "start_at") == 0) a->has_start_at = 1, code = quick_number(spec, value, &a->start_at);
        else if (strcmp(field, "reference_time") == 0) code = quick_number(spec, value, &a->reference_time);
        else if (strcmp(field, "name") == 0) snprintf(name, sizeof name, "%s", value);
        else if (strcmp(field, "clamp") == 0) a->clamp = strcmp(value, "1") == 0 || strcmp(value, "true") == 0;
        else if (strcmp(field, "blend") == 0) a->additive = strcmp(value, "additive") == 0;
        else if (strcmp(field, "repetitions") == 0) {
            double r;
            code = quick_number(spec, value, &r);
            if (code == CLI_OK && (r < 1 || r != floor(r) || r > 4294967294.0))
                code = quick_fail(spec, "bad repetitions");
            a->repetitions = (uint32_t)r;
        } else if (strcmp(field, "loop") == 0) {
            if (strcmp(value, "once") == 0) a->loop = GA_LOOP_ONCE;
            else if (strcmp(value, "repeat") == 0) a->loop = GA_LOOP_REPEAT;
            else if (strcmp(value, "pingpong") == 0) a->loop = GA_LOOP_PINGPONG;
            else code = quick_fail(spec, "loop must be once, repeat or pingpong");
        } else {
            code = quick_fail(spec, "unknown key (weight, time_scale, time, start_at, loop, repetitions, clamp, blend, "
                                    "reference_time, name)");
        }
    }
    free(copy);
    if (code != CLI_OK) return code;
    uint32_t existing;
    if (find_action(s, name, &existing))
        snprintf(name + strlen(name) / 2, sizeof name - strlen(name) / 2, "#%zu", index);
    a->name = strdup(name);
    return a->name ? CLI_OK : quick_fail(spec, "out of memory");
}

static int quick_scenario(const play_options* o, const ga_document* doc, play_scenario* s) {
    s->actions = (play_action*)calloc(o->quick_action_count, sizeof(play_action));
    s->deltas = (double*)calloc((size_t)o->count, sizeof(double));
    if (!s->actions || !s->deltas) return CLI_INVALID_INPUT;
    for (size_t i = 0; i < o->quick_action_count; i++) {
        s->action_count = i;
        int code = quick_action(o->quick_actions[i], doc, s, i);
        s->action_count = i + 1;
        if (code != CLI_OK) return code;
    }
    for (long i = 0; i < o->count; i++) s->deltas[i] = o->dt;
    s->delta_count = (size_t)o->count;
    s->time_scale = o->time_scale;
    s->sample_every = (uint32_t)o->sample_every;
    return CLI_OK;
}

/* ================================================================================================
 * Running and output
 * ============================================================================================== */

typedef struct play_state {
    const ga_document* doc;
    ga_rig* rig;
    ga_clip** clips;          /* per animation, built on first use */
    ga_clip** additive_clips; /* per action: its own additive clip (makeClipAdditive on a copy) */
    size_t additive_count;    /* entries of additive_clips */
    ga_mixer* mixer;
    float* world;
    float* joints;
    FILE* out;
    play_format format;
    ga_mixer_event* events; /* since the last recorded sample */
    size_t event_count, event_capacity;
    int first_sample;
} play_state;

static void json_floats(FILE* out, const float* values, size_t count) {
    fputc('[', out);
    for (size_t i = 0; i < count; i++) {
        if (i) fputc(',', out);
        cli_json_float(out, values[i]);
    }
    fputc(']', out);
}

static void json_name(FILE* out, ga_string name) {
    if (name.data && name.length) cli_json_string(out, name.data, name.length);
    else fputs("null", out);
}

static void json_action_name(FILE* out, const play_scenario* s, uint32_t action) {
    const char* name = s->actions[action].name;
    cli_json_string(out, name, strlen(name));
}

static void json_sample(play_state* st, const play_scenario* s, size_t update, double wall) {
    FILE* out = st->out;
    const ga_pose* pose = ga_mixer_pose(st->mixer);
    fprintf(out, "%s{\"update\":%zu,\"time\":%.17g,\"events\":[", st->first_sample ? "" : ",", update, wall);
    for (size_t i = 0; i < st->event_count; i++) {
        const ga_mixer_event* e = &st->events[i];
        fputs(i ? ",{\"type\":" : "{\"type\":", out);
        fputs(e->type == GA_MIXER_EVENT_LOOP ? "\"loop\",\"action\":" : "\"finished\",\"action\":", out);
        json_action_name(out, s, e->action);
        if (e->type == GA_MIXER_EVENT_LOOP) fprintf(out, ",\"loop_delta\":%d}", (int)e->loop_delta);
        else fprintf(out, ",\"direction\":%d}", (int)e->direction);
    }
    fputs("],\"actions\":[", out);
    for (uint32_t a = 0; a < (uint32_t)s->action_count; a++) {
        fputs(a ? ",{\"name\":" : "{\"name\":", out);
        json_action_name(out, s, a);
        fprintf(out, ",\"time\":%.17g,\"weight\":%.17g,\"time_scale\":%.17g,\"running\":%s}",
                ga_action_time(st->mixer, a), ga_action_effective_weight(st->mixer, a),
                ga_action_effective_time_scale(st->mixer, a), ga_action_is_running(st->mixer, a) ? "true" : "false");
    }
    fputs("],\"nodes\":[", out);
    for (uint32_t node = 0; node < st->doc->node_count; node++) {
        const ga_node* n = &st->doc->nodes[node];
        uint32_t slot = (uint32_t)ga_rig_node_slot(st->rig, node);
        fprintf(out, "%s{\"node\":%u,\"name\":", node ? "," : "", node);
        json_name(out, n->name);
        fprintf(out, ",\"parent\":%d,\"translation\":", (int)n->parent);
        json_floats(out, pose->translations + 3 * (size_t)slot, 3);
        fputs(",\"rotation\":", out);
        json_floats(out, pose->rotations + 4 * (size_t)slot, 4);
        fputs(",\"scale\":", out);
        json_floats(out, pose->scales + 3 * (size_t)slot, 3);
        fputs(",\"world\":", out);
        json_floats(out, st->world + 16 * (size_t)slot, 16);
        uint32_t weights = ga_rig_weights_count(st->rig, slot);
        if (weights) {
            fputs(",\"weights\":", out);
            json_floats(out, pose->weights + ga_rig_weights_offset(st->rig, slot), weights);
        }
        fputc('}', out);
    }
    fputs("],\"skins\":[", out);
    for (uint32_t skin = 0; skin < st->doc->skin_count; skin++) {
        const ga_skin* k = &st->doc->skins[skin];
        if (skin) fputc(',', out);
        if (ga_skin_joint_matrices(st->rig, skin, st->world, -1, st->joints) != GA_SUCCESS) continue;
        fprintf(out, "{\"skin\":%u,\"joints\":[", skin);
        for (uint32_t j = 0; j < k->joint_count; j++) fprintf(out, j ? ",%u" : "%u", k->joints[j]);
        fputs("],\"joint_matrices\":[", out);
        for (uint32_t j = 0; j < k->joint_count; j++) {
            if (j) fputc(',', out);
            json_floats(out, st->joints + 16 * (size_t)j, 16);
        }
        fputs("]}", out);
    }
    fputs("]}", out);
}

static void table_sample(play_state* st, const play_scenario* s, size_t update, double wall) {
    FILE* out = st->out;
    const ga_pose* pose = ga_mixer_pose(st->mixer);
    fprintf(out, "update %zu  t = %.9g s\n", update, wall);
    for (size_t i = 0; i < st->event_count; i++) {
        const ga_mixer_event* e = &st->events[i];
        if (e->type == GA_MIXER_EVENT_LOOP)
            fprintf(out, "  event loop      %-16s loop_delta %d\n", s->actions[e->action].name, (int)e->loop_delta);
        else fprintf(out, "  event finished  %-16s direction %d\n", s->actions[e->action].name, (int)e->direction);
    }
    fprintf(out, "  %-16s %12s %10s %10s  %s\n", "action", "time", "weight", "time_scale", "running");
    for (uint32_t a = 0; a < (uint32_t)s->action_count; a++)
        fprintf(out, "  %-16.16s %12.6g %10.6g %10.6g  %s\n", s->actions[a].name, ga_action_time(st->mixer, a),
                ga_action_effective_weight(st->mixer, a), ga_action_effective_time_scale(st->mixer, a),
                ga_action_is_running(st->mixer, a) ? "yes" : "no");
    fprintf(out, "  %5s  %-24s  %-32s  %-44s  %s\n", "node", "name", "translation", "rotation (x y z w)", "scale");
    for (uint32_t node = 0; node < st->doc->node_count; node++) {
        uint32_t slot = (uint32_t)ga_rig_node_slot(st->rig, node);
        const ga_string name = st->doc->nodes[node].name;
        const float* t = pose->translations + 3 * (size_t)slot;
        const float* r = pose->rotations + 4 * (size_t)slot;
        const float* sc = pose->scales + 3 * (size_t)slot;
        fprintf(out, "  %5u  %-24.24s  %10.5g %10.5g %10.5g  %10.5g %10.5g %10.5g %10.5g  %10.5g %10.5g %10.5g", node,
                name.length ? name.data : "-", (double)t[0], (double)t[1], (double)t[2], (double)r[0], (double)r[1],
                (double)r[2], (double)r[3], (double)sc[0], (double)sc[1], (double)sc[2]);
        uint32_t weights = ga_rig_weights_count(st->rig, slot);
        for (uint32_t w = 0; w < weights; w++)
            fprintf(out, "%s%.6g", w ? " " : "  weights ",
                    (double)pose->weights[ga_rig_weights_offset(st->rig, slot) + w]);
        fputc('\n', out);
    }
}

static int collect_events(play_state* st) {
    uint32_t count = 0, dropped = 0;
    const ga_mixer_event* events = ga_mixer_events(st->mixer, &count, &dropped);
    if (dropped) fprintf(stderr, "warning: %u mixer events dropped in one update\n", dropped);
    if (st->event_count + count > st->event_capacity) {
        size_t capacity = (st->event_count + count) * 2 + 16;
        ga_mixer_event* grown = (ga_mixer_event*)realloc(st->events, capacity * sizeof *grown);
        if (!grown) return CLI_INVALID_INPUT;
        st->events = grown;
        st->event_capacity = capacity;
    }
    if (count) memcpy(st->events + st->event_count, events, count * sizeof *events);
    st->event_count += count;
    return CLI_OK;
}

static void run_command(play_state* st, const play_command* c) {
    ga_mixer* m = st->mixer;
    switch (c->op) {
    case OP_PLAY: ga_action_play(m, c->action); break;
    case OP_STOP: ga_action_stop(m, c->action); break;
    case OP_RESET: ga_action_reset(m, c->action); break;
    case OP_PAUSE: ga_action_set_paused(m, c->action, 1); break;
    case OP_RESUME: ga_action_set_paused(m, c->action, 0); break;
    case OP_SET_TIME: ga_action_set_time(m, c->action, c->value); break;
    case OP_SET_WEIGHT: ga_action_set_weight(m, c->action, c->value); break;
    case OP_SET_TIME_SCALE: ga_action_set_time_scale(m, c->action, c->value); break;
    case OP_SET_LOOP: ga_action_set_loop(m, c->action, c->loop, c->repetitions); break;
    case OP_FADE_IN: ga_action_fade_in(m, c->action, c->duration); break;
    case OP_FADE_OUT: ga_action_fade_out(m, c->action, c->duration); break;
    case OP_CROSS_FADE_TO: ga_action_cross_fade(m, c->action, c->target, c->duration, c->warp); break;
    case OP_WARP: ga_action_warp(m, c->action, c->from, c->to, c->duration); break;
    case OP_HALT: ga_action_halt(m, c->action, c->duration); break;
    case OP_SYNC_WITH: ga_action_sync_with(m, c->action, c->target); break;
    case OP_COUNT: break;
    }
}

static int report(const char* what, ga_result result) {
    fprintf(stderr, "error: %s: %s\n", what, ga_result_string(result));
    return CLI_INVALID_INPUT;
}

/* Builds the mixer with the scenario's actions (three's order: setLoop, clamp, weight, time scale,
 * time, startAt; then play() in list order). */
static int setup(play_state* st, const play_scenario* s) {
    ga_result r = ga_rig_create(st->doc, NULL, &st->rig);
    if (r != GA_SUCCESS) return report("cannot build the rig", r);
    const uint32_t slots = ga_rig_node_count(st->rig);
    uint32_t max_joints = 1;
    for (uint32_t k = 0; k < st->doc->skin_count; k++)
        if (st->doc->skins[k].joint_count > max_joints) max_joints = st->doc->skins[k].joint_count;
    st->clips = (ga_clip**)calloc(st->doc->animation_count + 1u, sizeof(ga_clip*));
    st->additive_clips = (ga_clip**)calloc(s->action_count + 1u, sizeof(ga_clip*));
    st->additive_count = s->action_count;
    st->world = (float*)calloc(16 * (size_t)slots + 16, sizeof(float));
    st->joints = (float*)calloc(16 * (size_t)max_joints, sizeof(float));
    float* mask = (float*)calloc((size_t)slots + 1, sizeof(float));
    if (!st->clips || !st->additive_clips || !st->world || !st->joints || !mask) {
        free(mask);
        return report("setup", GA_ERROR_OUT_OF_MEMORY);
    }
    ga_mixer_options options;
    memset(&options, 0, sizeof options);
    options.max_actions = (uint32_t)s->action_count + 1;
    options.max_events = 4 * (uint32_t)s->action_count + 16;
    r = ga_mixer_create(st->rig, &options, &st->mixer);
    for (size_t i = 0; i < s->action_count && r == GA_SUCCESS; i++) {
        const play_action* a = &s->actions[i];
        ga_action_desc desc;
        memset(&desc, 0, sizeof desc);
        if (a->additive) { /* the action's own copy made additive once */
            ga_raw_clip* raw = NULL;
            r = ga_raw_clip_create(st->doc, a->animation, NULL, &raw);
            if (r == GA_SUCCESS) r = ga_raw_clip_make_additive(st->rig, raw, (float)a->reference_time, NULL);
            if (r == GA_SUCCESS) r = ga_clip_create_from_raw(st->rig, raw, NULL, &st->additive_clips[i]);
            ga_raw_clip_free(raw);
            desc.clip = st->additive_clips[i];
            desc.blend = GA_BLEND_ADDITIVE_CLIP;
        } else {
            if (!st->clips[a->animation])
                r = ga_clip_create(st->doc, st->rig, a->animation, NULL, &st->clips[a->animation]);
            desc.clip = st->clips[a->animation];
        }
        if (r != GA_SUCCESS) break;
        if (a->has_mask) {
            r = ga_mask_subtrees(st->rig, a->mask_nodes, a->mask_node_count, a->mask_exclude, a->mask_exclude_count,
                                 mask);
            desc.mask = mask;
        }
        uint32_t index = 0;
        if (r == GA_SUCCESS) r = ga_mixer_add_action(st->mixer, &desc, &index);
        if (r != GA_SUCCESS) break;
        ga_action_set_loop(st->mixer, index, a->loop, a->repetitions);
        ga_action_set_clamp_when_finished(st->mixer, index, a->clamp);
        ga_action_set_weight(st->mixer, index, a->weight);
        ga_action_set_time_scale(st->mixer, index, a->time_scale);
        ga_action_set_time(st->mixer, index, a->time);
        if (a->has_start_at) ga_action_start_at(st->mixer, index, a->start_at);
    }
    free(mask);
    if (r != GA_SUCCESS) return report("cannot build the mixer", r);
    ga_mixer_set_time_scale(st->mixer, s->time_scale);
    for (uint32_t i = 0; i < (uint32_t)s->action_count; i++)
        if (s->actions[i].playing) ga_action_play(st->mixer, i);
    return CLI_OK;
}

static void teardown(play_state* st) {
    ga_mixer_free(st->mixer);
    if (st->clips)
        for (uint32_t i = 0; i < st->doc->animation_count; i++) ga_clip_free(st->clips[i]);
    free(st->clips);
    if (st->additive_clips)
        for (size_t i = 0; i < st->additive_count; i++) ga_clip_free(st->additive_clips[i]);
    free(st->additive_clips);
    ga_rig_free(st->rig);
    free(st->world);
    free(st->joints);
    free(st->events);
}

static int run_scenario(play_state* st, const play_scenario* s, const char* file, const char* scenario_name) {
    int code = setup(st, s);
    if (code != CLI_OK) return code;
    FILE* out = st->out;
    if (st->format == PLAY_JSON) {
        fprintf(out, "{\"generator\":\"gltfanim %s\",\"file\":", ga_version());
        cli_json_string(out, file, strlen(file));
        fputs(",\"scenario\":", out);
        cli_json_string(out, scenario_name, strlen(scenario_name));
        fputs(",\"samples\":[", out);
    }
    st->first_sample = 1;
    double wall = 0;
    size_t next_command = 0;
    for (size_t u = 1; u <= s->delta_count && code == CLI_OK; u++) {
        while (next_command < s->command_count && wall >= s->commands[next_command].at - 1e-9)
            run_command(st, &s->commands[next_command++]);
        ga_mixer_update(st->mixer, s->deltas[u - 1]);
        wall += s->deltas[u - 1];
        code = collect_events(st);
        if (code != CLI_OK) break;
        if (u % s->sample_every == 0 || u == s->delta_count) {
            ga_pose_world(st->rig, ga_mixer_pose(st->mixer), st->world);
            if (st->format == PLAY_JSON) json_sample(st, s, u, wall);
            else table_sample(st, s, u, wall);
            st->first_sample = 0;
            st->event_count = 0;
        }
    }
    if (st->format == PLAY_JSON) fputs("]}\n", out);
    if (next_command < s->command_count)
        fprintf(stderr, "note: %zu command(s) after the last update never ran\n", s->command_count - next_command);
    return code;
}

/* ================================================================================================
 * Command line
 * ============================================================================================== */

static void print_help(void) {
    fputs("Usage: gltfanim play FILE --script SCENARIO.json [--format json|table] [-o OUT]\n"
          "       gltfanim play FILE --action ANIM[:key=value,...] [--action ...] [--dt D] [--count N]\n"
          "                          [--sample-every K] [--time-scale S] [--format json|table] [-o OUT]\n"
          "\n"
          "Plays animations of a glTF 2.0 file on the gltfanim mixer (three.js AnimationMixer semantics)\n"
          "and prints, after the updates, the events, the actions' state and every node's local TRS,\n"
          "world matrix and morph weights plus the skins' joint matrices (format gltfanim-play/1).\n"
          "\n"
          "Options:\n"
          "  --script FILE      a gltfanim-play/1 scenario (its \"asset\" field is ignored: FILE is used)\n"
          "  --action SPEC      quick form: an animation index or name, optionally followed by\n"
          "                     :key=value,... with keys weight, time_scale, time, start_at, loop\n"
          "                     (once|repeat|pingpong), repetitions, clamp (0|1), blend (normal|additive),\n"
          "                     reference_time, name; repeat for several layers\n"
          "  --dt D             quick form: seconds per update (default 0.016666666666666666)\n"
          "  --count N          quick form: number of updates (default 60)\n"
          "  --sample-every K   quick form: record every K-th update and the last (default 1)\n"
          "  --time-scale S     quick form: the mixer's time scale (default 1)\n"
          "  --format FORMAT    json (default) or table\n"
          "  -o, --output OUT   write to OUT instead of standard output\n"
          "  -h, --help         show this help and exit\n"
          "\n"
          "Exit status: 0 success, 1 the file could not be loaded, 2 usage error or a bad scenario\n"
          "(reported with the JSON pointer of the bad field).\n",
          stdout);
}

static const char* const verb = "play";

enum { OPT_SCRIPT = 256, OPT_FORMAT, OPT_ACTION, OPT_DT, OPT_COUNT, OPT_SAMPLE_EVERY, OPT_TIME_SCALE };

/* CLI_OK to go on, -1 after --help, else the exit code to stop with. */
static int parse_arguments(int argc, char** argv, play_options* o) {
    static const struct option long_options[] = {{"script", required_argument, NULL, OPT_SCRIPT},
                                                 {"format", required_argument, NULL, OPT_FORMAT},
                                                 {"output", required_argument, NULL, 'o'},
                                                 {"action", required_argument, NULL, OPT_ACTION},
                                                 {"dt", required_argument, NULL, OPT_DT},
                                                 {"count", required_argument, NULL, OPT_COUNT},
                                                 {"sample-every", required_argument, NULL, OPT_SAMPLE_EVERY},
                                                 {"time-scale", required_argument, NULL, OPT_TIME_SCALE},
                                                 {"help", no_argument, NULL, 'h'},
                                                 {NULL, 0, NULL, 0}};
    memset(o, 0, sizeof *o);
    o->dt = 1.0 / 60.0;
    o->count = 60;
    o->sample_every = 1;
    o->time_scale = 1;
    o->quick_actions = (const char**)calloc((size_t)argc + 1, sizeof(const char*));
    if (!o->quick_actions) return CLI_INVALID_INPUT;
    int first = 1, c;
    while ((c = cli_getopt(argc, argv, ":o:h", long_options, &first)) != -1) {
        const char* value = cli_optarg();
        unsigned long long number = 0;
        int code = CLI_OK;
        switch (c) {
        case OPT_SCRIPT: o->script = value; break;
        case 'o': o->output = value; break;
        case OPT_ACTION: o->quick_actions[o->quick_action_count++] = value; break;
        case OPT_FORMAT:
            if (strcmp(value, "json") == 0) o->format = PLAY_JSON;
            else if (strcmp(value, "table") == 0) o->format = PLAY_TABLE;
            else code = cli_usage(verb, "unknown format '%s' (expected json or table)", value);
            break;
        case OPT_DT:
            if (!cli_parse_double(value, &o->dt) || !(o->dt >= 0) || !isfinite(o->dt))
                code = cli_usage(verb, "--dt needs a number >= 0, got '%s'", value);
            break;
        case OPT_TIME_SCALE:
            if (!cli_parse_double(value, &o->time_scale) || !isfinite(o->time_scale))
                code = cli_usage(verb, "--time-scale needs a number, got '%s'", value);
            break;
        case OPT_COUNT:
        case OPT_SAMPLE_EVERY:
            code = cli_count_option(verb, c == OPT_COUNT ? "--count" : "--sample-every", value, 100000000ull, &number);
            if (code == CLI_OK && number < 1)
                code = cli_usage(verb, "%s needs a whole number >= 1, got '%s'",
                                 c == OPT_COUNT ? "--count" : "--sample-every", value);
            if (c == OPT_COUNT) o->count = (long)number;
            else o->sample_every = (long)number;
            break;
        case 'h': print_help(); return -1;
        default: return cli_getopt_error(verb, c, argv);
        }
        if (code != CLI_OK) return code;
    }
    int code = cli_one_operand(verb, argc, argv, &o->path);
    if (code != CLI_OK) return code;
    if (!o->script && !o->quick_action_count) return cli_usage(verb, "give --script SCENARIO or at least one --action");
    if (o->script && o->quick_action_count) return cli_usage(verb, "--script and --action exclude each other");
    return CLI_OK;
}

static const char* base_name(const char* path) {
    const char* slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

int cli_play(int argc, char** argv) {
    play_options o;
    int code = parse_arguments(argc, argv, &o);
    if (code != CLI_OK) {
        free((void*)o.quick_actions);
        return code < 0 ? CLI_OK : code;
    }
    ga_document* doc = NULL;
    code = cli_load(o.path, NULL, 0, &doc);
    play_scenario scenario;
    memset(&scenario, 0, sizeof scenario);
    if (code == CLI_OK) code = o.script ? load_scenario(o.script, doc, &scenario) : quick_scenario(&o, doc, &scenario);
    play_state st;
    memset(&st, 0, sizeof st);
    st.doc = doc;
    st.format = o.format;
    st.out = stdout; /* -o: stdout goes to a temporary file that becomes OUT only when all went well */
    cli_output output;
    if (code == CLI_OK) {
        code = cli_output_begin(verb, o.output, &output);
        if (code == CLI_OK) {
            code = run_scenario(&st, &scenario, base_name(o.path), o.script ? base_name(o.script) : "-");
            code = cli_output_end(verb, &output, code);
        }
    }
    teardown(&st);
    free_scenario(&scenario);
    ga_document_free(doc);
    free((void*)o.quick_actions);
    return code;
}
