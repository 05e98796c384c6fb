//! Independent jobs, each on its own thread where asked ([`crate::Settings::parallel`]): a
//! measurement's feet (a foot's samples read only its own measurement and contact points), or
//! the halves of a sample range, so that a machine with two cores does two in about the time of
//! one.

use std::thread;

/// `job` applied to every item, results in item order: on one scoped thread per item when
/// `parallel` and there is more than one item, else in sequence on the caller's thread. The
/// results do not depend on `parallel`. The first error in item order is returned, as the
/// sequential loop would return it; a job's panic is resumed on the caller's thread.
pub fn map_in_parallel<T, R, E>(parallel: bool, items: impl IntoIterator<Item = T>, job: impl Fn(T) -> Result<R, E> + Sync) -> Result<Vec<R>, E>
where
    T: Send,
    R: Send,
    E: Send,
{
    let items: Vec<T> = items.into_iter().collect();
    if !parallel || items.len() < 2 {
        return items.into_iter().map(job).collect();
    }
    let job = &job;
    thread::scope(|scope| {
        let handles: Vec<_> = items.into_iter().map(|item| scope.spawn(move || job(item))).collect();
        // Joined in order, every one of them, before any result is looked at.
        let joined: Vec<_> = handles.into_iter().map(|h| h.join()).collect();
        joined.into_iter().map(|r| r.unwrap_or_else(|panic| std::panic::resume_unwind(panic))).collect()
    })
}

#[cfg(test)]
mod tests {
    use super::map_in_parallel;

    #[test]
    fn results_keep_the_item_order_on_threads_and_in_sequence() {
        for parallel in [false, true] {
            let out: Result<Vec<usize>, ()> = map_in_parallel(parallel, [3usize, 1, 2], |x| Ok(10 * x));
            assert_eq!(out, Ok(vec![30, 10, 20]), "parallel = {parallel}");
        }
    }

    #[test]
    fn the_first_error_in_item_order_is_returned() {
        for parallel in [false, true] {
            let out: Result<Vec<usize>, String> =
                map_in_parallel(parallel, [0usize, 1, 2], |x| if x == 0 { Ok(x) } else { Err(format!("foot {x}")) });
            assert_eq!(out, Err("foot 1".to_string()), "parallel = {parallel}");
        }
    }

    #[test]
    fn jobs_may_mutate_their_own_item() {
        let mut feet = vec![vec![1.0], vec![2.0]];
        let lens: Result<Vec<usize>, ()> = map_in_parallel(true, feet.iter_mut(), |v| {
            v.push(0.5);
            Ok(v.len())
        });
        assert_eq!(lens, Ok(vec![2, 2]));
        assert_eq!(feet, vec![vec![1.0, 0.5], vec![2.0, 0.5]]);
    }

    #[test]
    fn a_panicking_job_panics_the_caller() {
        let caught = std::panic::catch_unwind(|| {
            let _: Result<Vec<()>, ()> = map_in_parallel(true, [0, 1], |x| if x == 1 { panic!("foot {x}") } else { Ok(()) });
        });
        assert!(caught.is_err());
    }
}
