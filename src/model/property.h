/* Rest values of resolved channel targets: what a property is when no animation drives it. Pure
 * lookups on a document (no allocation, thread-safe); used by the rig's property slots. */
#ifndef GA_MODEL_PROPERTY_H
#define GA_MODEL_PROPERTY_H

#include "model/target.h"

/* The value a resolved target (status GA_TARGET_RESOLVED) has when no animation drives it: its value
 * in the document, else its default (GA_DEFAULT_CONSTANT, mesh weights, the textureInfo's texCoord).
 * Writes target->components floats to `out` (bool: 0 or 1; int: the integer as a float; an array
 * element: 1 float) and returns true; returns false when the property is neither defined nor
 * defaulted. Node translation/rotation/scale/weights: the node's static values as ga_rig uses them. */
bool ga__target_rest_value(const ga_document* document, const ga_resolved_target* target, float* out);

#endif
