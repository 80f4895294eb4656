//! Nothing panics on odd input: non-finite poses, speeds and times, messages from strangers.

use proptest::prelude::*;
use shoal_baselines::{
    ApfFormationPilot, ApfParams, ApfPilot, Role, RrtParams, RrtPilot, SingleSetup, SplitPilot,
};
use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{
    BehaviorParams, FollowerSetup, LeaderSetup, MemberState, Message, MessageBody, Pilot,
};
use shoal_formation::Formation;
use shoal_geom::{Obstacle, Pose};

use crate::observe;

fn odd() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        -1e6..1e6f64,
    ]
}

fn pilots() -> Vec<Box<dyn Pilot>> {
    let leader = LeaderSetup {
        id: 0,
        goal: p(200.0, 0.0),
        original: Formation::paper_triangle(),
        narrow: Formation::paper_inline(),
    };
    let follower = FollowerSetup {
        id: 1,
        leader: 0,
        slot: 5, // no such slot in the triangle
    };
    let single = SingleSetup {
        id: 0,
        goal: p(200.0, 0.0),
    };
    vec![
        Box::new(ApfPilot::new(single, ApfParams::default()).expect("ok")),
        Box::new(RrtPilot::new(single, RrtParams::default()).expect("ok")),
        Box::new(
            ApfFormationPilot::new(Role::Leader(leader.clone()), ApfParams::default()).expect("ok"),
        ),
        Box::new(
            ApfFormationPilot::follower(
                FollowerSetup {
                    slot: 0,
                    ..follower
                },
                ApfParams::default(),
            )
            .expect("ok"),
        ),
        Box::new(ApfFormationPilot::follower(follower, ApfParams::default()).expect("ok")),
        Box::new(SplitPilot::new(Role::Leader(leader), BehaviorParams::default()).expect("ok")),
        Box::new(
            SplitPilot::follower(
                FollowerSetup {
                    slot: 0,
                    ..follower
                },
                BehaviorParams::default(),
            )
            .expect("ok"),
        ),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn odd_observations_do_not_panic(
        x in odd(), y in odd(), heading in odd(), speed in odd(), t in odd(),
        mx in odd(), ms in odd(), lt in odd(),
    ) {
        let obstacle = Obstacle::circle(p(30.0, 0.0), 5.0).expect("circle");
        let mut scan = ScriptedScan::new(vec![obstacle], 60.0, 64);
        let (ping, hulls) = scan.ping(0.0, &Pose::new(p(0.0, 0.0), 0.0), &[]);
        let leader = ScriptedLeader::new(Pose::new(p(mx, 0.0), heading), 1.5, Formation::paper_triangle());
        let inbox = [
            leader.broadcast(lt),
            Message {
                from: 7,
                sent_at_s: lt,
                body: MessageBody::Member(MemberState { pose: Pose::new(p(mx, y), 0.0), speed: ms }),
            },
        ];
        let pose = Pose { position: p(x, y), heading };
        for mut pilot in pilots() {
            for k in 0..3 {
                let time = if k == 1 { t } else { k as f64 };
                let mut outbox = Vec::new();
                let _ = pilot.decide(&observe(time, pose, speed, &ping, &hulls, &inbox), &mut outbox);
                prop_assert!(!outbox.is_empty());
            }
        }
    }
}
