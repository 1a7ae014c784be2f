/* KHR_animation_pointer rules beyond the Khronos validator, for the targets that validate.c does not
 * check itself (it covers pointer syntax, unresolvable pointers, node TRS / weights formats and
 * counts, matrix nodes and duplicates among node targets):
 *   KHR_ANIMATION_POINTER_TARGET_UNDEFINED  the property is not defined and has no value (no default,
 *                                           or its enclosing object is absent)
 *   KHR_ANIMATION_POINTER_TYPE_MISMATCH     output accessor type / component type vs the property
 *   KHR_ANIMATION_POINTER_INTERPOLATION     int and bool properties need STEP
 *   ANIMATION_DUPLICATE_TARGETS             the same material / camera / light / visibility property
 *                                           twice in one animation (as validate.c for node targets)
 * Linear in the channels (plus a sort per animation); scratch is one entry per channel. */
#include "core/internal.h"
#include "model/target.h"

#include <stdlib.h>

typedef struct ga_vp_target {
    const ga_target_template* row;
    uint32_t index;
    uint32_t channel;
} ga_vp_target;

static int ga__vp_compare(const void* pa, const void* pb) {
    const ga_vp_target* a = (const ga_vp_target*)pa;
    const ga_vp_target* b = (const ga_vp_target*)pb;
    if (a->row != b->row) return a->row < b->row ? -1 : 1;
    if (a->index != b->index) return a->index < b->index ? -1 : 1;
    return a->channel < b->channel ? -1 : (a->channel > b->channel ? 1 : 0);
}

/* Targets whose checks are ours: modelled objects other than node TRS / weights (validate.c's). */
static bool ga__vp_ours(const ga_resolved_target* t) {
    return t->row && t->row->location.holder != GA_HOLDER_NONE &&
           (t->status == GA_TARGET_RESOLVED || t->status == GA_TARGET_UNDEFINED);
}

/* Component types a property accepts: floats take any (normalized integers decode, plain integers
 * convert), int takes floats and plain integers, bool only unsigned bytes. */
static bool ga__vp_component_ok(ga_value_type type, const ga_accessor* output) {
    if (type == GA_VALUE_TYPE_BOOL) return output->component_type == GA_COMPONENT_UNSIGNED_BYTE;
    if (type == GA_VALUE_TYPE_INT) return output->component_type == GA_COMPONENT_FLOAT || !output->normalized;
    return true;
}

static void ga__vp_check_sampler(ga_diag_sink* sink, const ga_document* d, const ga_animation* animation, uint32_t a,
                                 uint32_t c, const ga_resolved_target* t) {
    const ga_animation_channel* channel = &animation->channels[c];
    if (channel->sampler < 0 || (uint32_t)channel->sampler >= animation->sampler_count) return;
    const ga_animation_sampler* sampler = &animation->samplers[channel->sampler];
    ga_ptr at;
    ga__ptr_set(&at, "/animations/%u/channels/%u/sampler", a, c);
    if (sampler->interpolation != GA_INTERPOLATION_UNKNOWN && !ga__target_allows(t, sampler->interpolation))
        ga__report(sink, GA_SEVERITY_ERROR, "KHR_ANIMATION_POINTER_INTERPOLATION", at.text,
                   "Animation pointer '%s' targets a %s property, which only STEP interpolation may animate.",
                   channel->pointer.data, ga__target_type_name(t->value_type));
    if (sampler->output < 0 || (uint32_t)sampler->output >= d->accessor_count) return;
    const ga_accessor* output = &d->accessors[sampler->output];
    ga_accessor_type expected = ga__target_accessor_type(t);
    if (output->type != expected)
        ga__report(sink, GA_SEVERITY_ERROR, "KHR_ANIMATION_POINTER_TYPE_MISMATCH", at.text,
                   "Animation pointer '%s' targets a %s property: the output accessor must be %s, not %s.",
                   channel->pointer.data, ga__target_type_name(t->value_type), ga_accessor_type_name(expected),
                   ga_accessor_type_name(output->type));
    else if (!ga__vp_component_ok(t->value_type, output))
        ga__report(sink, GA_SEVERITY_ERROR, "KHR_ANIMATION_POINTER_TYPE_MISMATCH", at.text,
                   "Animation pointer '%s' targets a %s property: output component type %u%s is not allowed "
                   "(bool: UNSIGNED_BYTE; int: FLOAT or a plain integer).",
                   channel->pointer.data, ga__target_type_name(t->value_type), (unsigned)output->component_type,
                   output->normalized ? " normalized" : "");
}

/* Same (row, object) twice: reported at the earlier channel's target, as validate.c does. */
static void ga__vp_check_duplicates(ga_diag_sink* sink, uint32_t a, ga_vp_target* targets, uint32_t count) {
    if (count < 2) return;
    qsort(targets, count, sizeof *targets, ga__vp_compare);
    for (uint32_t i = 1; i < count; i++) {
        if (targets[i].row != targets[i - 1].row || targets[i].index != targets[i - 1].index) continue;
        ga_ptr at;
        ga__ptr_set(&at, "/animations/%u/channels/%u/target", a, targets[i - 1].channel);
        ga__report(sink, GA_SEVERITY_ERROR, "ANIMATION_DUPLICATE_TARGETS", at.text,
                   "Animation channel has the same target as channel %u.", targets[i].channel);
    }
}

ga_result ga__validate_pointers(const ga_document* d, ga_diag_sink* sink, const ga_allocator* allocator) {
    uint32_t most = 0;
    for (uint32_t a = 0; a < d->animation_count; a++)
        if (d->animations[a].channels && d->animations[a].channel_count > most) most = d->animations[a].channel_count;
    if (most == 0) return GA_SUCCESS;
    ga_vp_target* targets = (ga_vp_target*)ga__alloc_array(allocator, most, sizeof *targets);
    if (!targets) return GA_ERROR_OUT_OF_MEMORY;
    for (uint32_t a = 0; a < d->animation_count; a++) {
        const ga_animation* animation = &d->animations[a];
        if (!animation->channels || (!animation->samplers && animation->sampler_count)) continue;
        uint32_t count = 0;
        for (uint32_t c = 0; c < animation->channel_count; c++) {
            const ga_animation_channel* channel = &animation->channels[c];
            if (channel->path != GA_PATH_POINTER) continue;
            ga_resolved_target t;
            ga__target_resolve_channel(d, channel, &t);
            if (!ga__vp_ours(&t)) continue;
            if (t.status == GA_TARGET_UNDEFINED) {
                ga_ptr at;
                ga__ptr_set(&at, "/animations/%u/channels/%u/target/extensions/KHR_animation_pointer/pointer", a, c);
                ga__report(sink, GA_SEVERITY_ERROR, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", at.text,
                           "Animation pointer '%s' targets a property that is not defined and has no value: %s.",
                           channel->pointer.data, t.reason);
            }
            ga__vp_check_sampler(sink, d, animation, a, c, &t);
            targets[count].row = t.row;
            targets[count].index = t.index;
            targets[count].channel = c;
            count++;
        }
        ga__vp_check_duplicates(sink, a, targets, count);
    }
    ga__free(allocator, targets);
    return GA_SUCCESS;
}
