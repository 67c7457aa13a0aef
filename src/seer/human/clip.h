// A segment's frames as one PNG sprite sheet (frames stacked top to bottom), the form in which
// the label store keeps them and the page draws them. Torch-free.
#pragma once

#include <vector>

#include "seer/core/image.h"
#include "seer/human/label_store.h"

namespace seer {

// Stacks equally sized frames into one image and encodes it as PNG; throws seer::Error when the
// frames are empty or differ in size.
Clip MakeClip(const std::vector<Image>& frames);

}  // namespace seer
