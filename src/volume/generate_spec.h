// The command-line form of a generated volume, "name[:key=value,...]":
//
//   sphere   sphere:res=64   torus:res=128,R=0.6,r=0.25   noise:seed=7,res=64
//   saddle:res=33,c=0.5   ml:res=41   hydrogen:res=128   nested:res=96
//
// Keys every generator takes:
//   res=N | NxNyNz                  voxels per axis
//   bounds=H | MIN,MAX | x0,y0,z0,x1,y1,z1   world box ([-H,H]^3, [MIN,MAX]^3, or
//                                   the min corner then the max corner)
//   spacing=S | Sx,Sy,Sz            explicit voxel spacing (the lattice starts
//                                   at the bounds' min corner)
// A token without '=' continues the previous key's list, which is how
// bounds=-1,-1,-0.5,1,1,0.5 reads. Field keys are listed by generatorHelp().
// An optional "generate:" prefix is accepted. Every problem is an isocut::Error
// naming the generator and key, listing the valid ones.
#pragma once

#include "volume/any_field.h"
#include "volume/dense_volume.h"
#include "volume/generate.h"

#include <string>
#include <string_view>
#include <vector>

namespace isocut {

struct GeneratorSpec {
    Field field;
    GridSpec grid;
    double threshold = 0.0;  // the field's natural threshold (so -T may be omitted)
    std::string source;      // "generate:" + the spec, e.g. "generate:torus:res=128"
};

GeneratorSpec parseGeneratorSpec(std::string_view spec);

// Samples the spec's field over its grid; the volume's source is spec.source.
DenseVolume generate(const GeneratorSpec& spec);

// "sphere", "nested", "torus", "hydrogen", "ml", "saddle", "noise".
std::vector<std::string> generatorNames();

// What --help prints: the spec syntax, the generic keys, and per generator its
// shape, default threshold, resolution, bounds and keys with their defaults.
std::string generatorHelp();

}  // namespace isocut
